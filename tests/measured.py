"""A hardware file as ``robobk doctor`` writes it, for tests that point ``robobk run`` at a
port that is not ``sim`` (a real arm's run requires one: docs/build.md, "Bring-up")."""

from __future__ import annotations

from pathlib import Path


def measured_hardware_file(directory) -> str:
    """Write ``measured.yaml`` in ``directory`` with the simulated arm's measured home
    positions and park pose (what doctor measures on it); returns its path."""
    from robobk.config.options import load_options
    from robobk.config.poses import load_poses
    from robobk.config.scenario import default_scenario

    o = load_options(None, load_poses(scenario=default_scenario())["home"])
    p = Path(directory) / "measured.yaml"
    p.write_text(f"home_steps: {list(o.home_steps)}\npark_steps: {list(o.park_steps)}\n")
    return str(p)
