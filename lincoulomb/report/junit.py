"""JUnit XML of a CI gate (`lincoulomb.gate`): the format GitHub Actions, GitLab CI and Jenkins display.

One ``<testsuite>`` per design file, one ``<testcase>`` per requirement (a
``<failure>`` with the reason where it fails); a design file that cannot be
judged is one ``<testcase>`` with an ``<error>`` (bad input) or a ``<failure>``
(a simulation that failed).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable
from typing import TYPE_CHECKING

from ..core.fmt import num

if TYPE_CHECKING:
    from ..design.gate import GateEntry

__all__ = ["MARKER", "junit_xml"]

#: The comment that marks a JUnit file as lincoulomb's (so a later run may replace it).
MARKER = b"<!-- written by lincoulomb check -->"


def _case(suite, classname, name, failure=None, error=None):
    case = ET.SubElement(suite, "testcase", classname=classname, name=name, time="0")
    if failure is not None:
        ET.SubElement(case, "failure", message=failure, type="requirement").text = failure
    if error is not None:
        ET.SubElement(case, "error", message=error, type="bad input").text = error
    return case


def junit_xml(entries: Iterable[GateEntry], name: str = "lincoulomb check") -> str:
    """The JUnit XML text (UTF-8, with declaration) of a list of `GateEntry`."""
    root = ET.Element("testsuites", name=name)
    totals = {"tests": 0, "failures": 0, "errors": 0}
    for entry in entries:
        suite = ET.SubElement(root, "testsuite", name=entry.name or entry.path, file=entry.path)
        classname = f"lincoulomb.{entry.kind or 'design'}.{entry.name or entry.path}"
        counts = {"tests": 0, "failures": 0, "errors": 0}
        if entry.error is not None:
            _case(suite, classname, "design file", error=entry.error)
            counts.update(tests=1, errors=1)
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
