"""JUnit XML of a CI gate (`lincoulomb.design.gate`): the format GitHub Actions, GitLab CI and Jenkins display.

One ``<testsuite>`` per design file, one ``<testcase>`` per requirement (a
``<failure>`` with the reason where it fails); a design file that cannot be
judged is one ``<testcase>`` with an ``<error>`` (bad input) or a ``<failure>``
(a simulation that failed); a skipped entry (a TOML file that is no design, a
hidden folder) one with ``<skipped>``. Every suite has the seconds its design
file took to read and judge (``time``) and when that started (``timestamp``,
local time); every testcase the seconds of the analysis its requirement came
from (`_case_times`), so that a CI shows where a gate spends its time. Every text
is well-formed XML 1.0 whatever the file names hold: control characters (and the
few code points XML forbids) are written as ``\\xNN`` / ``\\uNNNN``, as
`lincoulomb.core.text.one_line` shows them.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from datetime import datetime
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ..core.fmt import num
from ..core.text import one_line

if TYPE_CHECKING:
    from ..design.gate import GateEntry

__all__ = ["MARKER", "junit_xml", "xml_text"]

#: The comment that marks a JUnit file as lincoulomb's (so a later run may replace it).
MARKER = b"<!-- written by lincoulomb check -->"

#: What XML 1.0 does not allow in a document, after `one_line`: U+FFFE, U+FFFF (and any stray surrogate).
_NOT_XML = re.compile("[\ufffe\uffff\ud800-\udfff]")


def xml_text(text: str) -> str:
    r"""``text`` as XML 1.0 allows it: on one line, control characters written out.

    >>> xml_text("a\x1b[31mb\x07")
    'a\\x1b[31mb\\x07'
    """
    return _NOT_XML.sub(lambda m: f"\\u{ord(m.group()):04x}", one_line(text))


def _seconds(value: float) -> str:
    return f"{max(value, 0.0):.3f}"


def _case_times(entry: GateEntry) -> list[float]:
    """Seconds of each requirement's testcase: the time of the analysis it came from (`GateEntry.timings`),
    given to the first requirement that reads it; what no analysis timed (reading the file, loading the
    design, untimed work) goes to the first testcase, so the testcases add up to the suite's time."""
    rows = entry.requirements
    if not rows:
        return [entry.seconds]
    times, given = [], set()
    for r in rows:
        name = r.analysis or ""
        keys = [k for k in entry.timings if k not in given and (name == k or name.startswith(k + "."))]
        key = max(keys, key=len) if keys else None
        if key is not None:
            given.add(key)
        times.append(entry.timings[key] if key is not None else 0.0)
    times[0] += max(entry.seconds - sum(times), 0.0)
    return times


def _case(suite, classname, name, seconds=0.0, failure=None, error=None, skipped=None):
    case = ET.SubElement(suite, "testcase", classname=xml_text(classname), name=xml_text(name),
                         time=_seconds(seconds))
    if failure is not None:
        ET.SubElement(case, "failure", message=xml_text(failure), type="requirement").text = xml_text(failure)
    if error is not None:
        ET.SubElement(case, "error", message=xml_text(error), type="bad input").text = xml_text(error)
    if skipped is not None:
        ET.SubElement(case, "skipped", message=xml_text(skipped))
    return case


def junit_xml(entries: Iterable[GateEntry], name: str = "lincoulomb check") -> str:
    """The JUnit XML text (UTF-8, with declaration) of a list of `GateEntry`."""
    root = ET.Element("testsuites", name=xml_text(name))
    totals = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
    total = 0.0
    for entry in entries:
        suite = ET.SubElement(root, "testsuite", name=xml_text(entry.name or entry.path), file=xml_text(entry.path))
        if entry.started is not None:
            suite.set("timestamp", datetime.fromtimestamp(entry.started).isoformat(timespec="seconds"))
        suite.set("time", _seconds(entry.seconds))
        total += entry.seconds
        classname = f"lincoulomb.{entry.kind or 'design'}.{entry.name or entry.path}"
        counts = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
        if entry.error is not None:
            _case(suite, classname, "design file", entry.seconds, error=entry.error)
            counts.update(tests=1, errors=1)
        elif entry.skipped is not None:
            _case(suite, classname, "design file", entry.seconds, skipped=entry.skipped)
            counts.update(tests=1, skipped=1)
        elif entry.failure is not None:
            _case(suite, classname, "simulation", entry.seconds, failure=entry.failure)
            counts.update(tests=1, failures=1)
        else:
            for r, seconds in zip(entry.requirements, _case_times(entry)):
                reason = None if r.passed else (f"{r.name}: value {num(r.value)}, limit {num(r.limit)}"
                                                + (f"; {r.detail}" if r.detail else ""))
                _case(suite, classname, r.name, seconds, failure=reason)
                counts["tests"] += 1
                counts["failures"] += not r.passed
        for key, value in counts.items():
            suite.set(key, str(value))
            totals[key] += value
    for key, value in totals.items():
        root.set(key, str(value))
    root.set("time", _seconds(total))
    ET.indent(root)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + MARKER.decode() + "\n"
            + ET.tostring(root, encoding="unicode") + "\n")
