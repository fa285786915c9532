"""docs/safety-case.md is complete: every hazard is traced to a net property, a runtime check,
a firmware mechanism and tests that exist, with a command that re-runs the evidence."""

from __future__ import annotations

import re
import shlex
from pathlib import Path

import pytest
import yaml

from .. import mutations as catalogue

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "safety-case.md"

#: the hazards the case must cover (issue 13), by the words each section's title carries
HAZARDS = {
    "H1": ("spoon", "face", "eye"),
    "H2": ("fast motion", "face"),
    "H3": ("hot", "falling food"),
    "H4": ("stall", "lost position"),
    "H5": ("runaway", "host crash"),
    "H6": ("stuck", "cut e-stop"),
    "H7": ("vision false positive",),
    "H8": ("cannot stop",),
    "H9": ("unauthorised client",),
    "H10": ("contact", "spoon"),
    "H11": ("lunges", "leans", "spoon"),
    "H12": ("empty scoop", "falls"),
}
FIELDS = ("Net property", "Runtime check", "Firmware mechanism", "Tests", "Re-run", "Mutations")


def sections():
    text = DOC.read_text(encoding="utf-8")
    out = {}
    for m in re.finditer(r"^## (H\d+) — (.+?)\n(.*?)(?=^## |\Z)", text, re.S | re.M):
        out[m.group(1)] = (m.group(2), m.group(3))
    return out


def fields(body):
    out = {}
    for m in re.finditer(r"^- \*\*(.+?):\*\*(.*?)(?=^- \*\*|\Z)", body, re.S | re.M):
        out[m.group(1)] = " ".join(m.group(2).split())
    return out


def net_properties():
    ids = set()
    for f in ("feeding.properties.yaml", "composed.properties.yaml"):
        ids |= {p["id"] for p in yaml.safe_load((ROOT / "models" / f).read_text())["properties"]}
    return ids


def test_every_hazard_has_its_section_and_every_field():
    secs = sections()
    assert sorted(secs) == sorted(HAZARDS), sorted(secs)
    for hid, words in HAZARDS.items():
        title, body = secs[hid]
        assert all(w in title.lower() for w in words), (hid, title)
        f = fields(body)
        for name in FIELDS:
            assert len(f.get(name, "")) > 10, f"{hid}: no {name!r}"


@pytest.mark.parametrize("hid", sorted(HAZARDS))
def test_every_named_test_exists_and_covers_the_hazard(hid):
    f = fields(sections()[hid][1])
    named = re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", f["Tests"])
    assert len(named) >= 2, f"{hid}: expected at least two covering tests, found {named}"
    for path, name in named:
        src = ROOT / path
        assert src.is_file(), f"{hid}: {path} does not exist"
        assert re.search(rf"^def {name}\(", src.read_text(), re.M), f"{hid}: {path}::{name} " \
            "does not exist"
    # the command that re-runs the evidence runs the files the tests live in
    cmd = re.search(r"`(\.venv/bin/python -m pytest [^`]+)`", f["Re-run"])
    assert cmd, f"{hid}: no pytest command to re-run the evidence"
    targets = [a for a in shlex.split(cmd.group(1))[3:] if not a.startswith("-")]
    for path, _ in named:
        assert any(path == t or path.startswith(t.rstrip("/") + "/") for t in targets), \
            f"{hid}: the re-run command does not run {path}"
    for t in targets:
        assert (ROOT / t).exists(), f"{hid}: the re-run command names a missing {t}"


@pytest.mark.parametrize("hid", sorted(HAZARDS))
def test_named_properties_and_sources_are_the_projects(hid):
    f = fields(sections()[hid][1])
    props = set(re.findall(r"\bP(\d+)\b", f["Net property"]))
    assert props, f"{hid}: no net property named"
    assert {f"P{p}" for p in props} <= net_properties(), f"{hid}: {props}"
    runtime = set(re.findall(r"\bP(1[0-3])\b", f["Runtime check"]))
    for p in runtime:
        assert f"P{p}" in (ROOT / "robobk" / "safety.py").read_text()
    for path in re.findall(r"`((?:firmware|robobk)/[\w/.]+\.(?:cpp|py))`", " ".join(f.values())):
        assert (ROOT / path).is_file(), f"{hid}: {path} does not exist"


@pytest.mark.parametrize("hid", sorted(HAZARDS))
def test_each_hazard_names_a_mutation_one_of_its_tests_kills(hid):
    """The hazard's tests test the hazard: a mutation of its mechanism (tests/mutations/*.yaml)
    names one of them among the tests that must fail, and the mutation check
    (tests/test_mutations.py) applies it and requires that failure."""
    f = fields(sections()[hid][1])
    named = {f"{p}::{n}" for p, n in re.findall(r"`(tests/[\w/]+\.py)::(\w+)`", f["Tests"])}
    ids = re.findall(r"`([a-z0-9]+(?:-[a-z0-9]+)*)`", f["Mutations"])
    assert ids, f"{hid}: no mutation id named"
    known = catalogue.by_id()
    for i in ids:
        assert i in known, f"{hid}: mutation {i!r} is not in tests/mutations/*.yaml"
        assert catalogue.problems(known[i]) == [], catalogue.problems(known[i])
        kills = {k.split("[")[0] for k in known[i].get("kills")}
        assert kills & named, f"{hid}: mutation {i!r} is killed by {sorted(kills)}, none of " \
            "the hazard's tests"
