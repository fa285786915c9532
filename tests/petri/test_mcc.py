"""Contest formats: StateSpace against the oracles, deadlock against the verdict files,
and every property-file element on hand-made queries with known answers."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from petri.errors import NetFileError
from petri.fast import reachability_graph
from petri.io import load_net
from petri.mcc import answer, load_properties, loads_properties, state_space_lines
from robobk.cli import main

MCC = Path(__file__).resolve().parents[1] / "data" / "mcc"
MODELS = ["Philosophers-PT-000005", "TokenRing-PT-005", "SharedMemory-PT-000005",
          "IBM319-PT-none", "Dekker-PT-010", "Peterson-PT-2", "Philosophers-PT-000010"]


def _oracle(model):
    out = {}
    for line in (MCC / model / "StateSpace.oracle").read_text().splitlines():
        m = re.match(r"STATE_SPACE (\w+)\s+(\d+)", line)
        if m:
            out[m.group(1)] = int(m.group(2))
    return out


def _verdict(model, ref):
    text = (MCC / model / "GenericPropertiesVerdict.xml").read_text()
    return re.search(rf'reference="{ref}" value="(\w+)"', text).group(1)


@pytest.mark.parametrize("model", MODELS)
def test_state_space_and_deadlock_answers(model, capsys):
    assert main(["mcc", str(MCC / model), "--examination", "StateSpace"]) == 0
    got = {}
    for line in capsys.readouterr().out.splitlines():
        m = re.match(r"STATE_SPACE (\w+) (\d+) TECHNIQUES", line)
        got[m.group(1)] = int(m.group(2))
    want = _oracle(model)
    assert {k: got[k] for k in want} == want
    assert main(["mcc", str(MCC / model), "--examination", "ReachabilityDeadlock"]) == 0
    line = capsys.readouterr().out.strip()
    assert re.fullmatch(rf"FORMULA {model}-ReachabilityDeadlock-0 (TRUE|FALSE) TECHNIQUES.*", line)
    verdict = _verdict(model, "DEADLOCK")
    if verdict != "unknown":
        assert line.split()[2] == verdict.upper()


def _set(*props):
    body = "".join(f"<property><id>q{i}</id><formula>{f}</formula></property>"
                   for i, f in enumerate(props))
    return f'<?xml version="1.0"?><property-set xmlns="http://mcc.lip6.fr/">{body}</property-set>'


def test_every_examination_element(tmp_path):
    net = load_net(MCC / "Philosophers-PT-000005" / "model.pnml")
    g = reachability_graph(net)
    fork = [p for p in net.place_names if p.startswith("Fork")][0]
    eat = [p for p in net.place_names if p.startswith("Eat")]
    t0 = net.transition_names[0]
    tc = lambda *ps: "<tokens-count>" + "".join(f"<place>{p}</place>" for p in ps) + "</tokens-count>"
    const = lambda k: f"<integer-constant>{k}</integer-constant>"
    fire = lambda t: f"<is-fireable><transition>{t}</transition></is-fireable>"
    xml = _set(
        f"<place-bound><place>{fork}</place></place-bound>",                         # 1
        "<place-bound>" + "".join(f"<place>{p}</place>" for p in eat) + "</place-bound>",  # 2 eat at once
        f"<all-paths><globally><integer-le>{tc(fork)}{const(1)}</integer-le></globally></all-paths>",
        f"<exists-path><finally>{fire(t0)}</finally></exists-path>",
        f"<all-paths><globally><exists-path><finally>{fire(t0)}</finally></exists-path></globally></all-paths>",
        f"<exists-path><until><before><negation><deadlock/></negation></before><reach><deadlock/></reach></until></exists-path>",
        f"<all-paths><next><negation><deadlock/></negation></next></all-paths>",
        f"<exists-path><globally><negation><deadlock/></negation></globally></exists-path>",
        f"<all-paths><finally><deadlock/></finally></all-paths>",
        f"<all-paths><globally><disjunction><true/><false/></disjunction></globally></all-paths>",
    )
    (tmp_path / "CTLCardinality.xml").write_text(xml)
    props = load_properties(tmp_path / "CTLCardinality.xml")
    got = [line.split()[2] for line in answer(g, props)]
    # philosophers: forks 1-safe, at most 2 of 5 eat at once, deadlocks exist, infinite paths too
    assert got == ["1", "2", "TRUE", "TRUE", "FALSE", "TRUE", "TRUE", "TRUE", "FALSE", "TRUE"]


def test_bad_property_files_are_named():
    with pytest.raises(NetFileError, match="well-formed XML"):
        loads_properties("<property-set><property>", "x.xml")
    with pytest.raises(NetFileError, match="globally, finally, next or until"):
        loads_properties(_set("<all-paths><sometimes><true/></sometimes></all-paths>"), "x.xml")
    g = reachability_graph(load_net(MCC / "TokenRing-PT-005" / "model.pnml"))
    with pytest.raises(NetFileError, match="place ids"):
        answer(g, loads_properties(_set("<place-bound><place>nowhere</place></place-bound>")), "x")


def test_state_space_lines_format():
    g = reachability_graph(load_net(MCC / "TokenRing-PT-005" / "model.pnml"))
    assert state_space_lines(g)[0] == "STATE_SPACE STATES 166 TECHNIQUES EXPLICIT SEQUENTIAL_PROCESSING"


# The verdict file states REVERSIBLE true for the Peterson family with "No explanation"; on the
# P/T instance our graph (state and edge counts equal to the oracle's) has two terminal
# components and the initial marking in neither (docs/verification.md).
DISAGREE = {("Peterson-PT-2", "REVERSIBLE")}


@pytest.mark.parametrize("model", MODELS)
def test_behaviour_matches_the_generic_verdicts(model):
    from petri.behaviour import behaviour, terminal_components

    g = reachability_graph(load_net(MCC / model / "model.pnml"))
    b = behaviour(g)
    ours = {"SAFE": b["safe"], "DEADLOCK": b["deadlocks"] > 0, "REVERSIBLE": b["reversible"],
            "QUASI_LIVE": b["quasi_live"], "LIVE": b["live"]}
    text = (MCC / model / "GenericPropertiesVerdict.xml").read_text()
    for ref, mine in ours.items():
        m = re.search(rf'reference="{ref}" value="(\w+)">\s*<explanation>([^<]*)', text)
        value, why = m.group(1), m.group(2)
        if value == "unknown":
            continue
        want = value == "true" and "false in the P/T unfolding" not in why
        if (model, ref) in DISAGREE:
            comp, nc, terminal = terminal_components(g)
            assert mine is False and not terminal[comp[0]] and terminal.sum() == 2
            continue
        assert mine == want, (model, ref, why)
