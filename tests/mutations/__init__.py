"""The mutation catalogue: ``tests/mutations/*.yaml``, read and checked here.

Each file holds ``mutations:``, a list of entries (docs/safety-case.md, "The mutation
check")::

    - id: short-kebab-id          # unique across every file
      mechanism: the safety mechanism this breaks, in one line
      file: robobk/safety.py      # relative to the repository's root
      find: |                     # text that occurs exactly once in that file
        ...
      replace: |                  # the plausible mutation
        ...
      kills:                      # pytest node ids: at least one must FAIL under the mutation
        - tests/safety/test_safety_properties.py::test_p13_judges_every_joint_the_wrist_too

:func:`load` reads every file leniently (a file that does not parse is one broken entry, so
the suite still collects); :func:`problems` lists what is wrong with one entry, each
message naming the catalogue file, the entry and the key.
"""

from __future__ import annotations

import ast
import re
from dataclasses import dataclass, field
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[2]
DIR = Path(__file__).resolve().parent
KEYS = ("id", "mechanism", "file", "find", "replace", "kills")
ID = re.compile(r"^[a-z0-9]+(?:-[a-z0-9]+)*$")
NODE = re.compile(r"^(tests/[\w/]+\.py)::(\w+)(\[.*\])?$")


@dataclass
class Mutation:
    source: Path                 # the catalogue file
    index: int                   # its place in the file's list
    raw: object                  # the entry as read
    errors: list[str] = field(default_factory=list)   # file-level errors (unparsable)

    @property
    def id(self) -> str:
        i = self.raw.get("id") if isinstance(self.raw, dict) else None
        return i if isinstance(i, str) and i else f"{self.source.name}#{self.index}"

    def get(self, key):
        return self.raw.get(key) if isinstance(self.raw, dict) else None

    def where(self) -> str:
        src = self.source.relative_to(ROOT) if self.source.is_relative_to(ROOT) else self.source
        return f"{src}, mutation {self.index} ({self.id})"


def files(directory: Path = DIR) -> list[Path]:
    return sorted(directory.glob("*.yaml"))


def load(directory: Path = DIR) -> list[Mutation]:
    """Every entry of every catalogue file, in file order."""
    out = []
    for path in files(directory):
        try:
            data = yaml.safe_load(path.read_text(encoding="utf-8"))
        except (yaml.YAMLError, UnicodeDecodeError) as exc:
            out.append(Mutation(path, 0, None, [f"{path.relative_to(ROOT)}: not valid YAML: "
                                                f"{exc}"]))
            continue
        if not (isinstance(data, dict) and set(data) == {"mutations"}
                and isinstance(data["mutations"], list) and data["mutations"]):
            out.append(Mutation(path, 0, None, [
                f"{path.relative_to(ROOT)}: expected a mapping with one key, 'mutations', "
                f"holding a non-empty list, found {type(data).__name__} "
                f"{sorted(data) if isinstance(data, dict) else ''}".rstrip()]))
            continue
        out += [Mutation(path, i, m) for i, m in enumerate(data["mutations"])]
    return out


def _test_names(path: Path) -> set[str]:
    """Top-level ``test_*`` functions of a test file (what pytest collects by name)."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    return {n.name for n in tree.body
            if isinstance(n, (ast.FunctionDef, ast.AsyncFunctionDef)) and n.name.startswith("test_")}


def problems(m: Mutation, root: Path = ROOT) -> list[str]:
    """What is wrong with entry ``m`` (empty: it can be applied and run)."""
    if m.errors:
        return list(m.errors)
    w = m.where()
    if not isinstance(m.raw, dict):
        return [f"{w}: expected a mapping with keys {', '.join(KEYS)}, found "
                f"{type(m.raw).__name__}"]
    out = []
    unknown = sorted(set(map(str, m.raw)) - set(KEYS))
    if unknown:
        out.append(f"{w}: unknown key(s) {', '.join(unknown)} (expected {', '.join(KEYS)})")
    for k in KEYS:
        if k not in m.raw:
            out.append(f"{w}: missing key {k!r}")
    for k in ("id", "mechanism", "file", "find", "replace"):
        if k in m.raw and not (isinstance(m.raw[k], str) and m.raw[k].strip()):
            if not (k == "replace" and m.raw[k] == ""):
                out.append(f"{w}: {k}: expected a non-empty string, found {m.raw[k]!r}")
    if isinstance(m.raw.get("id"), str) and not ID.match(m.raw["id"]):
        out.append(f"{w}: id: expected kebab-case (a-z, 0-9, '-'), found {m.raw['id']!r}")
    if isinstance(m.raw.get("find"), str) and m.raw.get("find") == m.raw.get("replace"):
        out.append(f"{w}: replace: is the same text as find (no mutation)")
    target = m.raw.get("file")
    if isinstance(target, str) and target.strip():
        p = root / target
        if Path(target).is_absolute() or ".." in Path(target).parts:
            out.append(f"{w}: file: expected a path inside the repository, found {target!r}")
        elif not p.is_file():
            out.append(f"{w}: file: {target} does not exist")
        elif isinstance(m.raw.get("find"), str) and m.raw["find"]:
            n = p.read_text(encoding="utf-8").count(m.raw["find"])
            if n != 1:
                out.append(f"{w}: find: expected text that occurs exactly once in {target}, "
                           f"found it {n} times")
    kills = m.raw.get("kills")
    if "kills" in m.raw:
        if not (isinstance(kills, list) and kills and all(isinstance(k, str) for k in kills)):
            out.append(f"{w}: kills: expected a non-empty list of pytest node ids, found {kills!r}")
        else:
            for k in kills:
                mm = NODE.match(k)
                if not mm:
                    out.append(f"{w}: kills: expected 'tests/…/test_x.py::test_name', found {k!r}")
                    continue
                path, name = root / mm.group(1), mm.group(2)
                if not (path.is_file() and path.name.startswith("test_")):
                    out.append(f"{w}: kills: {mm.group(1)} is not a test file of the suite")
                elif name not in _test_names(path):
                    out.append(f"{w}: kills: {mm.group(1)} has no top-level test {name!r}")
    return out


def duplicate_ids(ms: list[Mutation]) -> list[str]:
    seen: dict[str, Mutation] = {}
    out = []
    for m in ms:
        if m.id in seen:
            out.append(f"{m.where()}: id {m.id!r} is already used by {seen[m.id].where()}")
        seen.setdefault(m.id, m)
    return out


def by_id(directory: Path = DIR) -> dict[str, Mutation]:
    return {m.id: m for m in load(directory)}
