"""The MCC comparison's reading of answers: both tools' lines, the contest's references, and
a disagreement shown as one."""

from __future__ import annotations

from benchmarks import mcc_queries as Q

DEKKER = Q.MCC / "Dekker-PT-010"


def test_answers_are_read_from_both_tools_lines():
    vp = ("FORMULA Dekker-PT-010-ReachabilityDeadlock-0 FALSE TECHNIQUES COLLATERAL_PROCESSING\n"
          "Query is NOT satisfied.")
    assert Q.answer_of(vp, "ReachabilityDeadlock") == "FALSE"
    assert Q.answer_of("STATE_SPACE STATES 6144 TECHNIQUES EXPLICIT", "StateSpace") == "6144"
    assert Q.answer_of("ERROR: syntax error", "ReachabilityDeadlock") is None


def test_references_come_from_the_contest_files():
    assert Q.reference(DEKKER, "StateSpace") == "6144"
    assert Q.reference(DEKKER, "ReachabilityDeadlock") == "FALSE"
    assert Q.reference(Q.MCC / "SharedMemory-PT-000005", "ReachabilityDeadlock") is None  # unknown


def test_verifypn_reads_the_query_file_as_xml():
    _, theirs = Q.commands("vp", DEKKER, "ReachabilityDeadlock")
    assert theirs[1:3] == ["-x", "1"] and theirs[-1].endswith("ReachabilityDeadlock.xml")


def test_a_disagreement_is_reported():
    sp = {"median": 1.0, "min": 1.0, "max": 1.0, "runs": 1}
    row = {"net": "N", "examination": "StateSpace", "ours": "10", "verifypn": "11", "reference": "10",
           "agree": False, "wall": sp, "cpu": sp, "vp_wall": sp, "vp_cpu": sp}
    md = Q.to_markdown([row, dict(row, net="M", verifypn="10", agree=True)], 1)
    assert "| N | StateSpace | 10 | 11 | 10 | NO |" in md and "DISAGREEMENTS: N StateSpace." in md


def test_agreement_needs_both_tools_and_the_known_reference():
    assert Q.agrees("TRUE", "TRUE", "TRUE") and Q.agrees("TRUE", "TRUE", None)
    assert not Q.agrees("TRUE", "FALSE", "TRUE")
    assert not Q.agrees("TRUE", "TRUE", "FALSE")       # both wrong against the contest
    assert not Q.agrees(None, None, None)               # no answer is no agreement
