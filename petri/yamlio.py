"""YAML reading that remembers where every value came from.

The loaders of :mod:`petri` (and of the robot's data files, which reuse this
module) must name the line of every mistake.  PyYAML's composer keeps the
position of each node; :func:`load_yaml` turns the node tree into plain Python
values and a table from key path to line number.

Examples
--------
>>> doc = load_yaml_text("a:\\n  b: [1, 2]\\n", "x.yaml")
>>> doc.data
{'a': {'b': [1, 2]}}
>>> doc.line(("a", "b"))
2
"""

from __future__ import annotations

import re
import sys
from pathlib import Path

from . import limits as L
from .errors import NetFileError

__all__ = ["YamlDoc", "load_yaml", "load_yaml_text", "type_name", "yaml11_surprise"]


#: PyYAML's reader compiles this class (every character YAML refuses) when it is imported; over
#: the whole of Unicode, Python's regex compiler takes a third of a small check's time on it.
_YAML_NON_PRINTABLE = "[^\x09\x0A\x0D\x20-\x7E\x85\xA0-\uD7FF\uE000-\uFFFD\U00010000-\U0010ffff]"
#: The same set written as the characters it holds (its complement in Unicode): a few ranges,
#: compiled in a fraction of that time (the same matches: tests/petri/test_yamlio_fast.py).
_NON_PRINTABLE = "[\x00-\x08\x0B\x0C\x0E-\x1F\x7F-\x84\x86-\x9F\uD800-\uDFFF\uFFFE\uFFFF]"


def _import_yaml():
    """Import PyYAML with its reader's pattern already compiled (as :data:`_NON_PRINTABLE`,
    placed in :mod:`re`'s cache under PyYAML's pattern, which PyYAML's ``re.compile`` then
    finds).  Where the cache is not the one of CPython 3.11-3.13 nothing is placed and PyYAML
    compiles its own pattern, only more slowly."""
    if "yaml" not in sys.modules:
        cache = getattr(re, "_cache", None)
        if isinstance(cache, dict):
            cache.setdefault((str, _YAML_NON_PRINTABLE, 0), re.compile(_NON_PRINTABLE))
    import yaml

    return yaml


yaml = _import_yaml()


def type_name(value) -> str:
    """A reader's name for the type of a YAML value (for error messages)."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"boolean {str(value).lower()}"
    if isinstance(value, int):
        return f"integer {value}"
    if isinstance(value, float):
        return f"number {value}"
    if isinstance(value, str):
        return f"string {L.excerpt(value)}"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


class YamlDoc:
    """Plain data read from a YAML file plus the line of every key path."""

    __slots__ = ("data", "file", "lines")

    def __init__(self, data, file: str | None, lines: dict | None = None):
        self.data = data
        self.file = file
        self.lines = {} if lines is None else lines

    def __repr__(self):
        return f"YamlDoc(data={self.data!r}, file={self.file!r}, lines={self.lines!r})"

    def __eq__(self, other):
        if type(other) is not YamlDoc:
            return NotImplemented
        return (self.data, self.file, self.lines) == (other.data, other.file, other.lines)

    __hash__ = None

    def line(self, path: tuple) -> int | None:
        """Line (1-based) of the value at ``path``, or of its nearest parent."""
        path = tuple(path)
        while path:
            if path in self.lines:
                return self.lines[path]
            path = path[:-1]
        return self.lines.get((), None)

    def where(self, path: tuple) -> str | None:
        """``"line N"`` for error messages, or ``None`` when unknown."""
        n = self.line(path)
        return None if n is None else f"line {n}"

    def error(self, path, expected, found, hint=None, cls=NetFileError):
        """Build (not raise) an error located at ``path``."""
        return cls(self.file, self.where(path), expected, found, hint)


def load_yaml(path, max_bytes: int = L.MAX_FILE_BYTES, max_nodes: int = L.MAX_YAML_NODES) -> YamlDoc:
    """Read a YAML file; a file that is not YAML raises :class:`NetFileError`.

    The file must be a regular file of at most ``max_bytes``
    (:data:`petri.limits.MAX_FILE_BYTES`; a device or a FIFO is refused before it is read),
    UTF-8, and within the limits of :func:`load_yaml_text`.
    """
    p = Path(path)
    data = L.read_bounded(p, "a YAML file", max_bytes)
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise NetFileError(
            str(p), f"byte {exc.start}", "UTF-8 text", "bytes that are not UTF-8"
        ) from None
    return load_yaml_text(text, str(p), max_nodes)


class _Counting:
    """Composing with PyYAML's composer, counting aliases and nesting as it goes."""

    def __init__(self, stream, file):
        self._init_parts(stream)
        self._file = file
        self._depth = 0
        self._aliases = 0
        self._nodes = 0
        self.max_nodes = L.MAX_YAML_NODES

    def _fail(self, expected, found):
        mark = self.peek_event().start_mark
        raise NetFileError(self._file, f"line {mark.line + 1}", expected, found)

    def compose_node(self, parent, index):
        # counted as it is composed: a huge list is refused before its node tree is built
        self._nodes += 1
        if self._nodes > self.max_nodes:
            self._fail(f"at most {self.max_nodes} values in a document", "more values")
        if self.check_event(yaml.AliasEvent):
            self._aliases += 1
            if self._aliases > L.MAX_YAML_ALIASES:
                self._fail(f"at most {L.MAX_YAML_ALIASES} aliases (*name) in a document",
                           "more aliases")
            return super().compose_node(parent, index)
        self._depth += 1
        if self._depth > L.MAX_NESTING:
            self._fail(f"collections nested at most {L.MAX_NESTING} deep", "deeper nesting")
        try:
            return super().compose_node(parent, index)
        finally:
            self._depth -= 1


if getattr(yaml, "__with_libyaml__", False):
    from yaml._yaml import CParser as _CParser

    class _BoundedLoader(_Counting, yaml.composer.Composer, _CParser,
                         yaml.constructor.SafeConstructor, yaml.resolver.Resolver):
        """libyaml's scanner and parser (PyYAML's C extension) under PyYAML's composer, which
        counts (the C composer cannot): the events come from C, the nodes are made here."""

        def _init_parts(self, stream):
            _CParser.__init__(self, stream)
            yaml.composer.Composer.__init__(self)
            yaml.constructor.SafeConstructor.__init__(self)
            yaml.resolver.Resolver.__init__(self)
else:  # pragma: no cover - PyYAML built without libyaml: all in Python
    class _BoundedLoader(_Counting, yaml.SafeLoader):
        """PyYAML's safe loader, counting aliases and nesting while it composes."""

        def _init_parts(self, stream):
            yaml.SafeLoader.__init__(self, stream)


def load_yaml_text(text: str, file: str | None = None, max_nodes: int = L.MAX_YAML_NODES) -> YamlDoc:
    """Parse YAML text; see :func:`load_yaml`.

    Limits (:mod:`petri.limits`): :data:`~petri.limits.MAX_YAML_ALIASES` alias
    references, :data:`~petri.limits.MAX_NESTING` levels of nesting,
    :data:`~petri.limits.MAX_YAML_NODES` values after alias expansion, no
    recursive alias, integers within 64 bits; at most ``max_nodes`` values, counted while
    the document is composed (a huge list is refused before its tree exists).

    YAML 1.1's surprises are refused, not read: sexagesimal numbers (``1:00`` would be 60),
    octal (``0755``, ``0o17``), underscores in numbers (``1_000``) and the booleans
    ``yes``/``no``/``on``/``off`` (``y``...): write the number or ``true``/``false``, or quote
    the string.

    >>> load_yaml_text("t: 1:00\\n", "s.yaml")
    Traceback (most recent call last):
    ...
    petri.errors.NetFileError: s.yaml, line 1: expected a decimal number (YAML 1.1 reads '1:00' as sexagesimal 60; write 60, or quote it), found '1:00'
    """
    if len(text) > L.MAX_FILE_BYTES:
        raise NetFileError(file, None, f"YAML text of at most {L.MAX_FILE_BYTES} characters",
                           f"{len(text)} characters")
    loader = None
    try:
        # the reader refuses non-printable characters as it is built: inside the boundary
        loader = _BoundedLoader(text, file)
        loader.max_nodes = max_nodes
        node = loader.get_single_node()
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}" if mark is not None else None
        problem = (exc.problem or exc.context or "a syntax error").strip()
        if "maximum nesting depth" in problem:  # libyaml's own limit, deeper than ours
            raise NetFileError(file, where, f"collections nested at most {L.MAX_NESTING} deep",
                               "deeper nesting") from None
        raise NetFileError(file, where, "valid YAML", L.excerpt(problem, 80)) from None
    except yaml.YAMLError as exc:  # a reader error: a character YAML does not allow
        raise NetFileError(file, None, "valid YAML", L.excerpt(str(exc).splitlines()[0], 80)) from None
    finally:
        if loader is not None:
            loader.dispose()
    if node is None:
        raise NetFileError(file, None, "a YAML mapping", "an empty document")
    doc = YamlDoc(None, file)
    conv = _Converter(doc, yaml.SafeLoader(""))
    size = conv.expanded_size(node, {})
    if size > max_nodes:
        conv.fail(node, f"at most {max_nodes} values (aliases expanded)",
                  f"{size} values (an alias bomb?)" if size < 10**15 else "more than 10^15 values")
    doc.data = conv.convert(node, ())
    return doc


_INT_TAG = "tag:yaml.org,2002:int"
_FLOAT_TAG = "tag:yaml.org,2002:float"
_BOOL_TAG = "tag:yaml.org,2002:bool"
_PLAIN_BOOLS = {"true", "false", "True", "False", "TRUE", "FALSE"}
_OCTAL = re.compile(r"[-+]?0(o|[0-7_]+$)")


def yaml11_surprise(node):
    """What YAML 1.1 would silently make of a plain scalar, or ``None`` when it reads plainly."""
    if not isinstance(node, yaml.ScalarNode) or node.style:  # plain: None, or "" from libyaml
        return None
    v = node.value
    if node.tag in (_INT_TAG, _FLOAT_TAG):
        if ":" in v:
            try:
                read = yaml.SafeLoader("").construct_object(node)
            except (yaml.YAMLError, ValueError):
                read = "?"
            return f"a decimal number (YAML 1.1 reads {v!r} as sexagesimal {read}; write {read}, or quote it)"
        if "_" in v:
            return (f"a number without underscores (YAML 1.1 reads {v!r} as "
                    f"{v.replace('_', '')}; write it so, or quote it)")
        if node.tag == _INT_TAG and _OCTAL.match(v) and v.lstrip("+-") != "0":
            return (f"a decimal integer (YAML 1.1 reads {v!r} as octal; write the decimal "
                    "value, or quote it)")
    if node.tag == _BOOL_TAG and v not in _PLAIN_BOOLS:
        return f"true or false (YAML 1.1 reads {v!r} as a boolean; quote it for a string)"
    return None


class _Converter:
    """Node tree → plain values, with the line of every key path, within the limits."""

    def __init__(self, doc, constructor):
        self.doc = doc
        self.constructor = constructor
        self.nodes = 0
        self.stack: set[int] = set()

    def fail(self, node, expected, found):
        raise NetFileError(self.doc.file, f"line {node.start_mark.line + 1}", expected, found)

    def expanded_size(self, node, memo) -> int:
        """Values the node stands for once every alias is expanded (memoised: linear)."""
        if not isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
            return 1
        key = id(node)
        if key in memo:
            if memo[key] is None:
                self.fail(node, "a tree of values", "a recursive alias")
            return memo[key]
        if len(self.stack) >= L.MAX_NESTING:
            self.fail(node, f"collections nested at most {L.MAX_NESTING} deep", "deeper nesting")
        memo[key] = None
        self.stack.add(key)
        kids = [c for pair in node.value for c in pair] if isinstance(node, yaml.MappingNode) else node.value
        total = 1 + sum(self.expanded_size(c, memo) for c in kids)
        self.stack.discard(key)
        memo[key] = min(total, 10**15)
        return memo[key]

    def convert(self, node, path):
        doc = self.doc
        self.nodes += 1
        if self.nodes > L.MAX_YAML_NODES:
            self.fail(node, f"at most {L.MAX_YAML_NODES} values (aliases expanded)",
                      "more (an alias bomb?)")
        doc.lines[path] = node.start_mark.line + 1
        if isinstance(node, (yaml.MappingNode, yaml.SequenceNode)):
            if id(node) in self.stack:
                self.fail(node, "a tree of values", "a recursive alias")
            if len(self.stack) >= L.MAX_NESTING:
                self.fail(node, f"collections nested at most {L.MAX_NESTING} deep", "deeper nesting")
            self.stack.add(id(node))
            try:
                if isinstance(node, yaml.MappingNode):
                    return self._mapping(node, path)
                return [self.convert(v, path + (i,)) for i, v in enumerate(node.value)]
            finally:
                self.stack.discard(id(node))
        surprise = yaml11_surprise(node)
        if surprise is not None:
            self.fail(node, surprise, L.excerpt(node.value))
        if node.tag == _INT_TAG:
            digits = sum(c.isdigit() for c in node.value)
            if digits > L.MAX_INT_DIGITS:
                self.fail(node, f"an integer within {L.MIN_INT}..{L.MAX_INT}",
                          f"an integer of {digits} digits")
        try:
            value = self.constructor.construct_object(node, deep=True)
        except (yaml.YAMLError, ValueError) as exc:
            self.fail(node, "a valid scalar", L.excerpt(str(exc).splitlines()[0], 80))
        if isinstance(value, int) and not isinstance(value, bool):
            L.check_int(value, doc.file, f"line {node.start_mark.line + 1}", "an integer")
        return value

    def _mapping(self, node, path):
        doc = self.doc
        out = {}
        for knode, vnode in node.value:
            key = self.convert(knode, path + ("<key>",))
            if isinstance(key, (dict, list)):
                self.fail(knode, "a plain key", "a compound key")
            if key in out:
                self.fail(knode, "each key once per mapping", f"key {L.excerpt(key)} repeated")
            out[key] = self.convert(vnode, path + (key,))
            doc.lines[path + (key,)] = knode.start_mark.line + 1
        doc.lines.pop(path + ("<key>",), None)
        return out
