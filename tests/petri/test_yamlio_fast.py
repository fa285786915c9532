"""The YAML reader's fast path: libyaml's events under the counting composer, and PyYAML's
reader pattern compiled from its cheaper equivalent (petri.yamlio)."""

import re
import subprocess
import sys

import pytest

from petri.errors import NetFileError
from petri.yamlio import _NON_PRINTABLE, _YAML_NON_PRINTABLE, load_yaml_text

ALL = "".join(map(chr, range(0x110000)))


def test_substitute_pattern_finds_the_same_characters_as_pyyamls():
    # every code point, surrogates included: the same positions.  re.UNICODE (the default for
    # text) makes another cache key: PyYAML's pattern itself is compiled, not the substitute
    ours = [m.start() for m in re.compile(_NON_PRINTABLE, re.UNICODE).finditer(ALL)]
    theirs = [m.start() for m in re.compile(_YAML_NON_PRINTABLE, re.UNICODE).finditer(ALL)]
    assert ours == theirs and len(ours) > 2000


def test_pyyaml_reader_uses_the_substitute_when_petri_imports_it_first():
    code = ("import petri.yamlio, yaml.reader, re; "
            "p = yaml.reader.Reader.NON_PRINTABLE.pattern; "
            "print(p == petri.yamlio._NON_PRINTABLE)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert r.stdout.strip() == "True"


@pytest.mark.parametrize("text, line", [("a: 1\nb: \x07\n", None), ("a: [1, 2\n", 2)])
def test_bad_characters_and_syntax_are_refused_with_their_place(text, line):
    with pytest.raises(NetFileError) as e:
        load_yaml_text(text, "x.yaml")
    assert "valid YAML" in str(e.value)
    if line:
        assert f"line {line}" in str(e.value)


def test_plain_and_quoted_scalars_keep_yaml_1_1_surprises_apart():
    # a plain 0755 is refused (octal in YAML 1.1), a quoted one is a string
    with pytest.raises(NetFileError, match="octal"):
        load_yaml_text("m: 0755\n", "x.yaml")
    assert load_yaml_text("m: '0755'\nn: \"yes\"\n", "x.yaml").data == {"m": "0755", "n": "yes"}


def test_lines_come_from_the_c_parser_marks():
    doc = load_yaml_text("a:\n  b:\n    - 1\n    - {c: 2}\n", "x.yaml")
    assert doc.line(("a", "b", 1, "c")) == 4 and doc.line(("a", "b", 0)) == 3
