"""JUnit XML of a CI gate (`lincoulomb.design.gate`): the format GitHub Actions, GitLab CI and Jenkins display.

One ``<testsuite>`` per design file, one ``<testcase>`` per requirement (a
``<failure>`` with the reason where it fails); a design file that cannot be
judged is one ``<testcase>`` with an ``<error>`` (bad input) or a ``<failure>``
(a simulation that failed); a skipped entry (a TOML file that is no design, a
hidden folder) one with ``<skipped>``. Every text is well-formed XML 1.0 whatever
the file names hold: control characters (and the few code points XML forbids)
are written as ``\\xNN`` / ``\\uNNNN``, as `lincoulomb.core.text.one_line` shows them.
"""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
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


def _case(suite, classname, name, failure=None, error=None, skipped=None):
    case = ET.SubElement(suite, "testcase", classname=xml_text(classname), name=xml_text(name), time="0")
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
    for entry in entries:
        suite = ET.SubElement(root, "testsuite", name=xml_text(entry.name or entry.path), file=xml_text(entry.path))
        classname = f"lincoulomb.{entry.kind or 'design'}.{entry.name or entry.path}"
        counts = {"tests": 0, "failures": 0, "errors": 0, "skipped": 0}
        if entry.error is not None:
            _case(suite, classname, "design file", error=entry.error)
            counts.update(tests=1, errors=1)
        elif entry.skipped is not None:
            _case(suite, classname, "design file", skipped=entry.skipped)
            counts.update(tests=1, skipped=1)
        elif entry.failure is not None:
            _case(suite, classname, "simulation", failure=entry.failure)
            counts.update(tests=1, failures=1)
        else:
            for r in entry.requirements:
                reason = None if r.passed else (f"{r.name}: value {num(r.value)}, limit {num(r.limit)}"
                                                + (f"; {r.detail}" if r.detail else ""))
                _case(suite, classname, r.name, failure=reason)
                counts["tests"] += 1
                counts["failures"] += not r.passed
        for key, value in counts.items():
            suite.set(key, str(value))
            totals[key] += value
    for key, value in totals.items():
        root.set(key, str(value))
    ET.indent(root)
    return ('<?xml version="1.0" encoding="UTF-8"?>\n' + MARKER.decode() + "\n"
            + ET.tostring(root, encoding="unicode") + "\n")
