"""What the command line imports: ``--help``, a small ``check`` and a small ``verify`` start
without the heavy libraries (numpy, numba, Drake, OpenCV); a large net still gets the compiled
engine.

Not timed (times belong to ``python -m benchmarks startup``): these assert which modules a
fresh process holds once the command has run, which is what the start-up time depends on.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
FEEDING = ROOT / "models" / "feeding.net.yaml"
HEAVY = ("numpy", "numba", "llvmlite", "scipy", "pydrake", "cv2")

PROBE = """
import contextlib, io, json, sys
from robobk.cli import main
out = io.StringIO()
code = None
if sys.argv[1:]:
    with contextlib.redirect_stdout(out):
        code = main(sys.argv[1:])
print(json.dumps({"code": code, "out": out.getvalue(),
                  "heavy": sorted({m.split(".")[0] for m in sys.modules} & set(%r))}))
""" % (HEAVY,)


def probe(*argv):
    env = dict(os.environ, PYTHONPATH=str(ROOT))
    r = subprocess.run([sys.executable, "-c", PROBE, *argv], capture_output=True, text=True,
                       env=env, cwd=ROOT, timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    return json.loads(r.stdout.strip().splitlines()[-1])


def test_importing_the_cli_loads_no_heavy_library():
    assert probe()["heavy"] == []


def test_help_loads_no_heavy_library():
    r = probe("--help")
    assert r["code"] == 0 and "check" in r["out"] and "verify" in r["out"]
    assert r["heavy"] == []


@pytest.mark.parametrize("argv", [["check", str(FEEDING)], ["check", "--json", str(FEEDING)],
                                  ["check", "--help"]], ids=["text", "json", "help"])
def test_small_check_loads_no_heavy_library(argv):
    r = probe(*argv)
    assert r["code"] == 0
    assert r["heavy"] == []


def test_the_compiled_engine_does_load_numba():
    # the probe's control: the same check on the compiled engine (which every net above the
    # plain search's threshold gets: tests/petri/test_quick.py) shows up in sys.modules
    r = probe("check", "--engine", "compiled", str(FEEDING))
    assert r["code"] == 0
    assert "reachable markings: 23" in r["out"]
    assert "numba" in r["heavy"] and "numpy" in r["heavy"]


def test_small_verify_loads_no_heavy_library(tmp_path):
    # CTL, invariants, siphons/traps, liveness and the timed T1-T6 of the feeding net, all on
    # the plain graph (tests/petri/test_plaingraph.py: the same report as the compiled one)
    r = probe("verify", str(FEEDING), "--json", "--out", str(tmp_path))
    assert r["code"] == 0
    rep = json.loads(r["out"][r["out"].index("{"):])
    assert rep["engine"] == "plain" and rep["states"] == 23 and rep["all_hold"]
    assert {p["id"] for p in rep["properties"]} >= {"P1", "P7", "T1", "T6"}
    assert rep["structural"]["p_invariants"] and rep["behaviour"]["live"] is not None
    assert r["heavy"] == []


def test_the_compiled_verify_does_load_numba(tmp_path):
    # the control of the test above: the same command on the compiled graph
    r = probe("verify", "--engine", "compiled", str(FEEDING), "--json", "--out", str(tmp_path))
    assert r["code"] == 0
    assert json.loads(r["out"][r["out"].index("{"):])["engine"] == "compiled"
    assert "numba" in r["heavy"] and "numpy" in r["heavy"]


def test_the_bundle_check_loads_no_compiled_kernels():
    # robobk.config.bundle's check before motion: the bound model's properties on the plain
    # graph (robobk.safety itself still imports numpy, which simulate/run load anyway)
    code = ("import sys, json\n"
            "from petri.io import load_net\n"
            "from robobk.config.bundle import verify_bundle\n"
            "from robobk.safety import load_safety_limits\n"
            "from robobk.supervisor import load_config\n"
            "cfg = 'models/supervisor.yaml'\n"
            "res = verify_bundle(load_net('models/feeding.net.yaml'), load_config(cfg), "
            "load_safety_limits(cfg))\n"
            "print(json.dumps({'res': res, 'mods': sorted(sys.modules)}))")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=ROOT,
                       env=dict(os.environ, PYTHONPATH=str(ROOT)), timeout=300)
    assert r.returncode == 0, r.stderr[-2000:]
    out = json.loads(r.stdout.strip().splitlines()[-1])
    assert out["res"]["P1"] is True and out["res"]["P9e"] is True
    assert not {"numba", "llvmlite", "scipy"} & {m.split(".")[0] for m in out["mods"]}
    assert "petri.plaingraph" in out["mods"] and "petri.fast" not in out["mods"]
