"""What the command line imports: ``--help`` and a small ``check`` start without the heavy
libraries (numpy, numba, Drake, OpenCV); a large net still gets the compiled engine.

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
