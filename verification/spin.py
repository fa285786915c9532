"""Cross-check with SPIN: export to Promela, run ``spin -a``, compile ``pan``, compare.

SPIN must be installed (Debian package ``spin``) and a C compiler present;
without them :func:`run_spin` raises :class:`SpinError` (a missing tool is a
failure, never a silent skip).
"""

from __future__ import annotations

import re
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from petri.errors import PetriError
from petri.promela import to_promela

__all__ = ["SpinError", "run_spin", "cross_check"]


class SpinError(PetriError):
    """SPIN or the C compiler is missing, failed, or disagrees with our checker."""


def run_spin(net, *, bfs: bool = True, workdir=None, memory_mb: int = 8192,
             timeout: float = 1800, hash_bits: int = 24, bounds=None, opt: str = "-O0") -> dict:
    """Run SPIN's exhaustive safety search on ``net``.

    Returns ``{"states", "transitions", "deadlock", "errors", "seconds",
    "memory_mb", "command"}`` parsed from ``pan``'s output (``seconds`` is the
    search time of ``pan`` alone; ``memory_mb`` SPIN's own total).  ``opt`` is
    the C optimisation level: ``-O0`` compiles a big ``pan.c`` in seconds
    where ``-O2`` takes minutes; benchmarks pass ``-O2``.
    """
    spin, cc = shutil.which("spin"), shutil.which("gcc") or shutil.which("cc")
    if spin is None:
        raise SpinError("SPIN not found: install the Debian package 'spin'")
    if cc is None:
        raise SpinError("no C compiler (gcc) found to build SPIN's verifier")
    own = workdir is None
    d = Path(tempfile.mkdtemp(prefix="robobk-spin-")) if own else Path(workdir)
    d.mkdir(parents=True, exist_ok=True)
    try:
        (d / "model.pml").write_text(to_promela(net, bounds), encoding="utf-8")
        r = subprocess.run([spin, "-a", "model.pml"], cwd=d, capture_output=True, text=True,
                           timeout=timeout)
        if r.returncode != 0:
            raise SpinError(f"spin -a failed: {(r.stdout + r.stderr).strip()[:400]}")
        vec = max(1024, 4 * len(net.places) + 256)
        flags = [opt, "-DSAFETY", "-DNOREDUCE", f"-DMEMLIM={memory_mb}", f"-DVECTORSZ={vec}"]
        if bfs:
            flags.append("-DBFS")
        r = subprocess.run([cc, *flags, "-o", "pan", "pan.c"], cwd=d, capture_output=True,
                           text=True, timeout=timeout)
        if r.returncode != 0:
            raise SpinError(f"compiling pan failed: {r.stderr.strip()[:400]}")
        # the depth limit applies to BFS too: the composed model's depth grows with k
        args = ["./pan", "-c0", f"-w{hash_bits}", "-m20000000"]
        t0 = time.perf_counter()
        r = subprocess.run(args, cwd=d, capture_output=True, text=True, timeout=timeout)
        wall = time.perf_counter() - t0
        out = r.stdout + r.stderr
        if "Search not completed" in out or "aborting" in out or "max search depth too small" in out:
            raise SpinError("SPIN's search did not complete: " + out.strip()[:400])
        m = re.search(r"(\d+) states, stored", out)
        if not m:
            raise SpinError(f"could not read pan's state count: {out.strip()[-400:]}")
        tr = re.search(r"(\d+) transitions", out)
        err = re.search(r"errors: (\d+)", out)
        mem = re.search(r"([\d.]+)\s+total actual memory usage", out)
        el = re.search(r"pan: elapsed time ([\d.e+-]+) seconds", out)
        errors = int(err.group(1)) if err else 0
        return {
            "states": int(m.group(1)),
            "transitions": int(tr.group(1)) if tr else None,
            "deadlock": errors > 0 and "invalid end state" in out,
            "errors": errors,
            "seconds": float(el.group(1)) if el else wall,
            "wall_seconds": wall,
            "memory_mb": float(mem.group(1)) if mem else None,
            "command": "spin -a; gcc " + " ".join(flags) + "; " + " ".join(args),
            "truncated": "max search depth too small" in out,
        }
    finally:
        if own:
            shutil.rmtree(d, ignore_errors=True)


def cross_check(net, our_states: int, our_deadlock: bool, **kw) -> dict:
    """Compare our state count and deadlock verdict with SPIN's.

    Returns the comparison (``agree`` true or false); the caller decides how
    loudly to fail (``robobk verify`` exits 1 and prints both figures).
    """
    res = run_spin(net, **kw)
    # pan counts the step into the initial state as a transition: theirs = ours + 1
    agree = res["states"] == our_states and res["deadlock"] == our_deadlock
    return {"tool": "SPIN", "their_states": res["states"], "our_states": our_states,
            "their_deadlock": res["deadlock"], "our_deadlock": our_deadlock, "agree": agree,
            "spin": res}
