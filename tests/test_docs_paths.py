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
