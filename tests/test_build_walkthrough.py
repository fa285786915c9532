"""docs/build.md, followed as written: the maker's path from flashing to a first meal, rehearsed
on the simulated board.

The bring-up section's ``sh`` blocks are the steps, in the order the guide gives them (a
``text`` block after one is what the maker types at its prompt).  Each ``robobk`` command
runs in one fresh directory (what one step writes, the next reads: the hardware file, the
views, the calibrated camera file), on the firmware in simavr, with the guide's own rule:
``--port sim`` for ``--port /dev/ttyACM0``, no ``--camera 0`` (the twin's rendered view);
``runs/run-<time>`` is the directory the run wrote.  Flashing needs the board: its make
line is shown with ``make -n`` and checked to call avrdude on the port.  A command the
walkthrough does not know fails it, so a new step cannot go untested.

Each step passes when it exits 0 and writes what the guide says it writes.  One test per
step; a step runs the steps before it first (the walk is shared by the module).
"""

from __future__ import annotations

import contextlib
import glob
import io
import json
import math
import os
import re
import shlex
import shutil
import subprocess
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
GUIDE = ROOT / "docs" / "build.md"

# the steps share one walk: under pytest-xdist they must run in one worker (make test uses
# --dist loadgroup), or each worker would walk the path again
pytestmark = pytest.mark.xdist_group("build-walkthrough")


def guide_steps(text: str) -> list[tuple[str, str | None]]:
    """``(command line, typed input or None)`` for each command of the bring-up section's
    ``sh`` blocks, in order; continuation lines (``\\``) joined."""
    section = text[text.index("## Bring-up"):]
    blocks = re.findall(r"^[ \t]*```(sh|text)\n(.*?)^[ \t]*```", section, re.S | re.M)
    steps: list[list] = []
    for kind, body in blocks:
        body = re.sub(r"\\\n\s*", " ", body)
        lines = [" ".join(ln.split()) for ln in body.splitlines() if ln.strip()]
        if kind == "text":
            assert steps, "docs/build.md: a text block before any command"
            steps[-1][1] = "\n".join(lines) + "\n"
        else:
            steps.extend([ln, None] for ln in lines)
    return [(c, i) for c, i in steps]


def rehearsal(cmd: str, workdir: Path) -> list[str]:
    """The guide's rule for the simulated board, applied to one command line."""
    argv = shlex.split(cmd)
    out = []
    k = 0
    while k < len(argv):
        a = argv[k]
        if a == "--port":
            out += ["--port", "sim"]
            k += 2
            continue
        if a == "--camera":
            k += 2                               # the twin's rendered view
            continue
        if "<time>" in a:
            runs = sorted(glob.glob(str(workdir / "runs" / "run-*")))
            assert len(runs) == 1, f"{cmd!r}: expected the one run's directory, found {runs}"
            a = a.replace("runs/run-<time>", os.path.relpath(runs[0], workdir))
        if "*" in a:
            found = sorted(glob.glob(a, root_dir=workdir))
            assert found, f"{cmd!r}: {a} matches nothing"
            out += found
        else:
            out.append(a)
        k += 1
    return out


class Walk:
    """The guide's steps and what each printed; ``upto(n)`` runs steps 0..n once each."""

    def __init__(self, workdir: Path):
        self.dir = workdir
        self.steps = guide_steps(GUIDE.read_text(encoding="utf-8"))
        self.done: list[dict] = []

    def upto(self, n: int) -> dict:
        while len(self.done) <= n:
            k = len(self.done)
            if self.done and self.done[-1]["code"] != 0:
                pytest.fail(f"step {k - 1} ({self.done[-1]['cmd']!r}) failed: the walk stops there")
            self.done.append(self._run(*self.steps[k]))
        return self.done[n]

    def _run(self, cmd: str, typed: str | None) -> dict:
        import sys

        from robobk.cli import main

        words = shlex.split(cmd)
        t0 = time.monotonic()
        if words[0] == "make":
            assert shutil.which("avrdude"), "avrdude is not on PATH (make setup installs it)"
            p = subprocess.run(["make", "-n", *words[1:]], cwd=ROOT, capture_output=True, text=True,
                               timeout=60)
            res = {"code": p.returncode, "out": p.stdout, "err": p.stderr}
        elif words[0] == "robobk":
            argv = rehearsal(cmd, self.dir)[1:]
            out, err = io.StringIO(), io.StringIO()
            old_cwd, old_in = os.getcwd(), sys.stdin
            os.chdir(self.dir)
            sys.stdin = io.StringIO(typed or "")
            try:
                with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
                    code = main(argv)
            finally:
                os.chdir(old_cwd)
                sys.stdin = old_in
            res = {"code": code, "out": out.getvalue(), "err": err.getvalue(), "argv": argv}
        else:
            pytest.fail(f"docs/build.md: the walkthrough does not know how to rehearse {cmd!r}")
        res.update(cmd=cmd, typed=typed, seconds=round(time.monotonic() - t0, 1))
        return res


@pytest.fixture(scope="module")
def walk(tmp_path_factory):
    return Walk(tmp_path_factory.mktemp("maker"))


def test_the_guide_gives_the_path_in_order():
    """The steps the issue asks for, in an order where each finds what it reads."""
    names = [" ".join(c.split()[:3 if c.startswith("robobk calibrate") else 2])
             for c, _ in guide_steps(GUIDE.read_text(encoding="utf-8"))]
    assert names == ["make -C", "robobk doctor", "robobk calibrate capture",
                     "robobk calibrate intrinsics", "robobk calibrate handeye",
                     "robobk verify-model", "robobk jog", "robobk run", "robobk replay"], names


def test_the_rehearsal_rule():
    steps = guide_steps("## Bring-up\n```sh\nrobobk x --port /dev/ttyACM0 --camera 0 \\\n"
                        "    --bites 1\n```\n\n```text\nwhere\n```\n")
    assert steps == [("robobk x --port /dev/ttyACM0 --camera 0 --bites 1", "where\n")]
    assert rehearsal(steps[0][0], Path(".")) == ["robobk", "x", "--port", "sim", "--bites", "1"]


STEPS = guide_steps(GUIDE.read_text(encoding="utf-8"))


def _ok(r):
    assert r["code"] == 0, f"{r['cmd']!r} exited {r['code']}:\n{r['out'][-2000:]}\n{r['err'][-2000:]}"


def _camera(path):
    from robobk.vision.camera import load_camera
    return load_camera(path)


def check(name, r, d: Path):
    """What the guide says each step writes."""
    _ok(r)
    if name == "make":                           # the avrdude line on the maker's port
        assert re.search(r"avrdude -p m328p -c arduino -P /dev/ttyACM0 .*-U flash:w:build/robobk.hex",
                         r["out"]), r["out"]
    elif name == "doctor":
        hw = yaml.safe_load((d / "hardware.yaml").read_text())
        assert len(hw["home_steps"]) == 4 and all(isinstance(x, int) for x in hw["home_steps"])
        assert "all checks passed; wrote hardware.yaml" in r["out"]
    elif name == "capture":
        views = yaml.safe_load((d / "views" / "views.yaml").read_text())
        assert len(views) == 12 and all((d / "views" / v["image"]).is_file() for v in views)
    elif name == "intrinsics":                   # the twin's camera is models/camera.yaml's
        got, true = _camera(d / "my-camera.yaml"), _camera(None)
        assert abs(got.fx / true.fx - 1) < 0.01 and abs(got.fy / true.fy - 1) < 0.01, r["out"]
    elif name == "handeye":                      # the mount within 2 mm and 1 degree
        E = np.linalg.inv(_camera(None).X_3C) @ _camera(d / "my-camera.yaml").X_3C
        assert np.linalg.norm(E[:3, 3]) < 0.002, r["out"]
        assert math.degrees(math.acos(min(1.0, (np.trace(E[:3, :3]) - 1) / 2))) < 1.0, r["out"]
    elif name == "verify-model":
        assert (d / "verification-report" / "model-report.html").is_file()
        m = re.search(r"(\d+)/\1 model checks passed", r["out"])
        assert m, r["out"][-500:]
        said = re.search(r"check the model: (\d+) checks", GUIDE.read_text(encoding="utf-8"))
        assert said and said.group(1) == m.group(1), "docs/build.md gives another number of checks"
    elif name == "jog":                          # look_at_bowl re-taught 2 degrees along J1
        from robobk.config.poses import load_poses
        shipped, taught = load_poses()["look_at_bowl"], load_poses(d / "my-poses.yaml")["look_at_bowl"]
        assert np.degrees(taught - shipped) == pytest.approx([-2, 0, 0, 0], abs=0.2), r["out"]
    elif name == "run":
        runs = sorted((d / "runs").glob("run-*"))
        assert len(runs) == 1
        s = json.loads((runs[0] / "summary.json").read_text())
        assert s["bites_delivered"] == 1 and s["trail"][-1] == "X0" and s["ok"], s["why"]
        assert (runs[0] / "log.jsonl").is_file() and (runs[0] / "summary.html").is_file()
        # the whole cycle on the firmware, the twin judging it (this is the suite's one meal
        # on the simulated firmware at default settings)
        records = [json.loads(line) for line in (runs[0] / "log.jsonl").read_text().splitlines()]
        faults = [(round(x["t"], 2), x["name"], x["data"]) for x in records
                  if x["kind"] == "plant" and not x["name"].startswith("move_")]
        assert s["trail"] == ["X0", "X1", "X2", "X3", "X4", "X5", "X6", "X7", "X0"], (
            s["trail"], faults)
        places = [ln.split("place ")[1].split()[0] for ln in r["err"].splitlines()
                  if ln.startswith("t=")]
        assert places == s["trail"], r["err"][-2000:]
        # the face, the mouth and the food found by the detectors on the twin's rendered frames
        assert s["vision"]["perception"] == "camera" and s["vision"]["frames"] > 0
        assert s["violations"] == [] and s["rejected"] == 0 and s["link"]["reconnects"] == 0
        # P12's speed near the face held, and the spoon did come near it (the check could fail)
        assert 0.0 < s["peak_speed_near_face_mps"] <= 0.05
        assert records[0]["kind"] == "start" and records[-1]["kind"] == "end"
        assert records[-1]["plant"]["homed"] == 0x0F   # the plant that ran was the firmware
        assert "bites 1/1" in r["err"]           # the progress lines as it goes
        from tests.htmlpage import Page          # the report: the bite, the states, the log
        page = Page((runs[0] / "summary.html").read_text())
        assert [row[0] for row in page.rows("bites")] == ["1"]
        assert [row[0] for row in page.rows("states")] == s["trail"]
        assert all((runs[0] / href).is_file() for href in page.links) and "log.jsonl" in page.links
    elif name == "replay":
        assert "P10-P13 pass" in r["out"] and "same as the run's summary" in r["out"], r["out"]
    else:
        pytest.fail(f"no check for {name}")


def _name(cmd):
    w = cmd.split()
    return w[2] if w[1] == "calibrate" else "make" if w[0] == "make" else w[1]


@pytest.mark.parametrize("n", range(len(STEPS)), ids=[f"{k}-{_name(c)}" for k, (c, _) in enumerate(STEPS)])
def test_step(walk, n):
    r = walk.upto(n)
    check(_name(r["cmd"]), r, walk.dir)
