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


def test_large_check_loads_the_compiled_engine():
    # the control: a net over the plain search's threshold does load numba, and says so
    r = probe("check", "--json", str(ROOT / "tests" / "data" / "mcc" / "Philosophers-PT-000010"
                                     / "model.pnml"))
    assert r["code"] == 1 and json.loads(r["out"])["states"] == 59049
    assert "numba" in r["heavy"]
