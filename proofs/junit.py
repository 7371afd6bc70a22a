"""JUnit XML from a results document: one test suite per paper, one test case per claim.

A claim whose verdict differs from its expected verdict is a ``<failure>``; a claim with
no check yet (expected NOT_CHECKED) is ``<skipped>``.
"""
from __future__ import annotations

import re
import xml.etree.ElementTree as ET

__all__ = ["junit_xml"]

_NOT_XML = re.compile("[^\t\n\r\x20-\ud7ff\ue000-\ufffd\U00010000-\U0010ffff]")


def _text(value: object) -> str:
    """Text that XML 1.0 can hold (control characters become U+FFFD)."""
    return _NOT_XML.sub("\ufffd", str(value))


def junit_xml(document: dict) -> str:
    root = ET.Element("testsuites", name="dqverify")
    by_paper: dict[str, list[dict]] = {}
    for record in document["claims"]:
        by_paper.setdefault(record["paper"], []).append(record)
    timing = document.get("timing", {}).get("claims", {})
    total_fail = total_tests = total_skip = 0
    total_time = 0.0
    for paper, records in by_paper.items():
        failures = sum(1 for r in records if not r["as_expected"])
        skipped = sum(1 for r in records if r["as_expected"] and r["verdict"] == "NOT_CHECKED")
        suite_time = sum(timing.get(r["id"], 0.0) for r in records)
        total_time += suite_time
        suite = ET.SubElement(root, "testsuite", name=paper, tests=str(len(records)), failures=str(failures),
                              errors="0", skipped=str(skipped), time=f"{suite_time:.3f}")
        for record in records:
            case = ET.SubElement(suite, "testcase", classname=f"dqverify.{paper}", name=record["id"],
                                 time=f"{timing.get(record['id'], 0.0):.3f}")
            if not record["as_expected"]:
                failure = ET.SubElement(case, "failure", type="VerdictChanged",
                                        message=_text(f"expected {record['expected']}, got {record['verdict']}"))
                failure.text = _text(f"{record['reason']}\nscope: {record['scope']}")
            elif record["verdict"] == "NOT_CHECKED":
                ET.SubElement(case, "skipped", message=_text(record["reason"] or "no check yet"))
            out = ET.SubElement(case, "system-out")
            out.text = _text(f"{record['verdict']}: {record['scope']}")
        total_fail += failures
        total_tests += len(records)
        total_skip += skipped
    root.set("tests", str(total_tests))
    root.set("failures", str(total_fail))
    root.set("errors", "0")
    root.set("skipped", str(total_skip))
    root.set("time", f"{total_time:.3f}")
    return ET.tostring(root, encoding="unicode", xml_declaration=True) + "\n"
