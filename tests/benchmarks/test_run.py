"""The benchmark page writer: ``--only`` re-measures one area and keeps the others."""

from __future__ import annotations

import json
import types

import pytest

from benchmarks import run


def _area(name, value):
    mod = types.SimpleNamespace(to_markdown=lambda res: f"{name} measured {res['x']}")
    return (name, f"Area {name}", mod, lambda quick=False: {"x": value + (0.5 if quick else 0)})


@pytest.fixture
def areas(monkeypatch):
    values = {"a": 1, "b": 2}
    monkeypatch.setattr(run, "SECTIONS", [_area("a", values["a"]), _area("b", values["b"])])

    def remeasure(**new):            # the next run measures other figures
        values.update(new)
        monkeypatch.setattr(run, "SECTIONS", [_area(n, v) for n, v in values.items()])
    return remeasure


def test_a_whole_run_writes_every_section_with_its_provenance(tmp_path, areas):
    out = tmp_path / "bench.md"
    assert run.main(["--out", str(out)]) == 0
    page = out.read_text()
    assert "a measured 1" in page and "b measured 2" in page
    assert page.count("_Measured by `make bench` on") == 2
    data = json.loads(out.with_suffix(".json").read_text())
    assert set(data["sections"]) == {"a", "b"}
    assert data["sections"]["b"]["figures"] == {"x": 2}


def test_only_replaces_its_area_and_keeps_the_others(tmp_path, areas):
    out = tmp_path / "bench.md"
    run.main(["--out", str(out)])
    areas(a=10, b=20)
    assert run.main(["--out", str(out), "--only", "a", "--quick-section", "a"]) == 0
    page = out.read_text()
    assert "a measured 10.5" in page and "(its shorter run)" in page
    assert "b measured 2" in page and "b measured 20" not in page
    assert page.index("Area a") < page.index("Area b")          # the areas' order is kept


def test_only_refuses_to_mix_machines(tmp_path, areas, monkeypatch, capsys):
    out = tmp_path / "bench.md"
    run.main(["--out", str(out)])
    before = out.read_text()
    real = run.machine
    monkeypatch.setattr(run, "machine", lambda: {**real(), "cores": 64})
    assert run.main(["--out", str(out), "--only", "a"]) == 2
    err = capsys.readouterr().err
    assert "another machine" in err and "cores: 2 there, 64 here" in err
    assert out.read_text() == before                            # nothing lost


def test_a_corrupt_previous_page_is_a_clear_error(tmp_path, areas, capsys):
    out = tmp_path / "bench.md"
    out.with_suffix(".json").write_text("{not json")
    assert run.main(["--out", str(out), "--only", "a"]) == 2
    assert "expected the JSON a previous run wrote" in capsys.readouterr().err


@pytest.mark.parametrize("make", [
    lambda p: p,                                          # a directory
    lambda p: p / "missing" / "bench.md",                 # no such directory
    lambda p: p / "bench.txt",                            # not a Markdown page
    lambda p: ((p / "bench.json").mkdir(), p / "bench.md")[1],   # its JSON's place is taken
], ids=["directory", "no-parent", "suffix", "json-is-a-directory"])
def test_an_out_that_cannot_be_written_is_refused_before_anything_runs(tmp_path, monkeypatch,
                                                                       capsys, make):
    ran = []
    mod = types.SimpleNamespace(to_markdown=lambda res: "")
    monkeypatch.setattr(run, "SECTIONS", [("a", "Area a", mod, lambda quick=False: ran.append(1))])
    out = make(tmp_path)
    assert run.main(["--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"bench: --out {out}: expected a Markdown file") and "found" in err
    assert ran == []                                       # nothing was measured


def test_a_bound_the_measurement_does_not_meet_fails_the_run(tmp_path, monkeypatch, capsys):
    """vision's placement_mm says FAIL when the fused p99 exceeds feeding.placement_error_mm:
    the page is written, and the run exits 1 naming it."""
    mod = types.SimpleNamespace(to_markdown=lambda res: "measured")
    for verdict, rc in (("PASS", 0), ("FAIL", 1)):
        monkeypatch.setattr(run, "SECTIONS", [(
            "vision", "Vision", mod, lambda quick=False, v=verdict: {"placement_mm": {"verdict": v}})])
        assert run.main(["--out", str(tmp_path / f"{verdict}.md")]) == rc
        assert (tmp_path / f"{verdict}.md").exists()
    assert "placement_mm: FAIL" in capsys.readouterr().err
