"""PNML import: the Model Checking Contest's files, pages, references, namespaces."""

from pathlib import Path

import pytest

from petri.io import load_net, loads_pnml
from petri.statespace import explore

MCC = Path(__file__).resolve().parents[1] / "data" / "mcc"
MODELS = sorted(p.parent.name for p in MCC.glob("*/model.pnml"))


def oracle(model: str) -> dict:
    out = {}
    for line in (MCC / model / "StateSpace.oracle").read_text().splitlines():
        parts = line.split()
        if len(parts) >= 3 and parts[0] == "STATE_SPACE":
            out[parts[1]] = int(parts[2])
    return out


def test_the_contest_models_are_here():
    assert len(MODELS) >= 7, f"expected the MCC models in {MCC}"


@pytest.mark.parametrize("model", MODELS)
def test_mcc_model_state_space_matches_oracle(model):
    net = load_net(MCC / model / "model.pnml")
    ref = oracle(model)
    ss = explore(net)
    assert ss.num_states == ref["STATES"]
    if "TRANSITIONS" in ref:
        assert ss.num_edges == ref["TRANSITIONS"]
    assert max(ss.place_bounds().values()) == ref["MAX_TOKEN_IN_PLACE"]
    assert ss.max_tokens_per_marking() == ref["MAX_TOKEN_PER_MARKING"]


def test_nested_pages_references_and_default_weight():
    text = """<?xml version="1.0"?>
<pnml xmlns="http://www.pnml.org/version-2009/grammar/pnml">
 <net id="nested" type="http://www.pnml.org/version-2009/grammar/ptnet">
  <name><text>A nested net</text></name>
  <page id="top">
   <place id="p1"><name><text>start</text></name><initialMarking><text>2</text></initialMarking></place>
   <page id="inner">
     <transition id="t1"><name><text>t1</text></name></transition>
     <referencePlace id="r1" ref="p2"/>
     <arc id="a1" source="p1" target="t1"><inscription><text>2</text></inscription></arc>
     <arc id="a2" source="t1" target="r1"/>
   </page>
   <place id="p2"/>
  </page>
 </net>
</pnml>"""
    net = loads_pnml(text)
    assert net.place_names == ("p1", "p2")
    assert net.place("p1").description == "start"
    assert dict(net.transition("t1").inputs) == {"p1": 2}
    assert dict(net.transition("t1").outputs) == {"p2": 1}
    assert net.initial_marking == (2, 0)


def test_pnml_without_namespace_and_inhibitor_type():
    text = """<pnml><net id="n" type="http://www.pnml.org/version-2009/grammar/ptnet"><page id="g">
      <place id="a"/><place id="g1"/><transition id="t"/>
      <arc id="x" source="a" target="t"/>
      <arc id="y" source="g1" target="t"><type value="inhibitor"/></arc>
    </page></net></pnml>"""
    net = loads_pnml(text)
    assert dict(net.transition("t").inhibitors) == {"g1": 1}
    assert dict(net.transition("t").inputs) == {"a": 1}
