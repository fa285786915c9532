"""Every repository path the documentation names exists: docs/*.md, README.md and
firmware/README.md may point only at files and folders that ship.

A path is a token starting with one of the repository's top folders (``models/``,
``robobk/``, ``docs/``...), in back-quotes or as a Markdown link, resolved from the root, the
document's folder or (for firmware/README.md) ``firmware/``.  Globs and placeholders
(``*``, ``<name>``), the outputs the commands write (``runs/``, ``build/``...) and the
example file names of error messages are not paths to check."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
DOCS = sorted((ROOT / "docs").glob("*.md")) + [ROOT / "README.md", ROOT / "firmware" / "README.md"]
TOP = ("models", "robobk", "docs", "tests", "firmware", "scripts", "verification", "petri",
       "benchmarks", "protocol", "fuzz")
#: what the commands write, not what ships
OUTPUTS = ("runs/", "build/", "firmware/build/", "verification-report/", "out/")
#: file names that appear in quoted error messages, as the user's files
EXAMPLES = {"models/typo.yaml", "models/x.properties.yaml"}
TOKEN = re.compile(r"(?<![\w./-])((?:%s)/[\w./-]*[\w/])" % "|".join(TOP))
LINK = re.compile(r"\]\(([^)#\s]+)")


def _missing(doc: Path) -> list[str]:
    text = doc.read_text(encoding="utf-8")
    found = [(m.group(1), text[m.end():m.end() + 1]) for m in TOKEN.finditer(text)]
    found += [(m.group(1), "") for m in LINK.finditer(text)
              if not m.group(1).startswith(("http", "mailto"))]
    out = []
    for name, after in found:
        if (after and after in "*<{") or name in EXAMPLES or name.startswith(OUTPUTS):
            continue                      # a glob, a placeholder, an output, an example
        if not any((base / name).exists() for base in (ROOT, doc.parent, ROOT / "firmware")):
            out.append(name)
    return sorted(set(out))


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: str(d.relative_to(ROOT)))
def test_every_path_the_docs_name_exists(doc):
    assert _missing(doc) == [], f"{doc.relative_to(ROOT)} names paths that do not ship"


def test_the_check_finds_a_missing_path(tmp_path):
    bad = tmp_path / "page.md"
    bad.write_text("See `models/no-such-file.yaml` and [the guide](docs/nowhere.md); "
                   "`models/person*.yaml` and `runs/simulate-1/log.jsonl` are fine.\n")
    assert _missing(bad) == ["docs/nowhere.md", "models/no-such-file.yaml"]


def test_the_build_guides_commands_parse():
    """Every ``robobk`` command line in docs/build.md's examples is one the CLI accepts (its
    options exist, its values are in range): the guide cannot drift from the commands."""
    import shlex

    from robobk.cli import build_parser

    text = (ROOT / "docs" / "build.md").read_text(encoding="utf-8")
    blocks = re.findall(r"^[ \t]*```(?:sh)?\n(.*?)^[ \t]*```", text, re.S | re.M)
    lines = " ".join(re.sub(r"\\\n\s*", " ", b) for b in blocks).replace(" robobk ", "\nrobobk ")
    cmds = [ln.strip() for ln in lines.splitlines() if ln.strip().startswith("robobk ")]
    # inline command lines (a command with options; a bare `robobk doctor` is a name)
    cmds += [c for c in re.findall(r"`(robobk [^`]+)`", " ".join(text.split())) if " --" in c]
    parser = build_parser()
    checked = 0
    for cmd in cmds:
        argv = shlex.split(cmd)[1:]
        try:
            parser.parse_args(argv)
        except SystemExit as exc:
            raise AssertionError(f"docs/build.md: {cmd!r} is refused by the CLI") from exc
        checked += 1
    assert checked >= 8, cmds
