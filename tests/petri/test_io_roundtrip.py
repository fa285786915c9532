"""Round trips: load(dump(net)) == net for YAML and PNML; DOT is well formed."""

import shutil
import subprocess

import pytest
from hypothesis import given, settings

from petri.examples import mutex_net, philosophers, producer_consumer
from petri.io import dumps_pnml, dumps_yaml, loads_pnml, loads_yaml_net, to_dot
from petri.testing import nets


@settings(max_examples=200, deadline=None)
@given(nets())
def test_yaml_round_trip(net):
    assert loads_yaml_net(dumps_yaml(net)) == net


@settings(max_examples=200, deadline=None)
@given(nets())
def test_pnml_round_trip(net):
    assert loads_pnml(dumps_pnml(net)) == net


@pytest.mark.parametrize("net", [mutex_net(), philosophers(3), producer_consumer(4)], ids=str)
def test_yaml_to_pnml_to_yaml(net):
    assert loads_yaml_net(dumps_yaml(loads_pnml(dumps_pnml(net)))) == net


def test_dot_renders_with_graphviz(tmp_path):
    dot = shutil.which("dot")
    assert dot, "Graphviz 'dot' is required (Debian package graphviz)"
    src = to_dot(producer_consumer(3), highlight_transitions=["produce"])
    out = subprocess.run([dot, "-Tsvg"], input=src, capture_output=True, text=True, check=True).stdout
    assert "<svg" in out and "produce" in out and "buffer" in out
    # a marked place's label is two lines (name, tokens): no backslash-n printed in the drawing
    assert "\\n" not in out and ">●</text>" in out, out


def test_yaml_dump_is_readable():
    text = dumps_yaml(mutex_net(), header="two processes")
    assert text.startswith("# two processes\n")
    assert "inputs: [idle1, lock]" in text
