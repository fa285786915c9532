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

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from .errors import NetFileError

__all__ = ["YamlDoc", "load_yaml", "load_yaml_text", "type_name"]


def type_name(value: Any) -> str:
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
        return f"string {value!r}"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


@dataclass
class YamlDoc:
    """Plain data read from a YAML file plus the line of every key path."""

    data: Any
    file: str | None
    lines: dict[tuple, int] = field(default_factory=dict)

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


def load_yaml(path) -> YamlDoc:
    """Read a YAML file; a file that is not YAML raises :class:`NetFileError`."""
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise NetFileError(str(p), None, "an existing file", "no such file") from None
    except IsADirectoryError:
        raise NetFileError(str(p), None, "a file", "a directory") from None
    except UnicodeDecodeError as exc:
        raise NetFileError(
            str(p), f"byte {exc.start}", "UTF-8 text", "bytes that are not UTF-8"
        ) from None
    return load_yaml_text(text, str(p))


def load_yaml_text(text: str, file: str | None = None) -> YamlDoc:
    """Parse YAML text; see :func:`load_yaml`."""
    try:
        node = yaml.compose(text, Loader=yaml.SafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}" if mark is not None else None
        problem = (exc.problem or exc.context or "a syntax error").strip()
        raise NetFileError(file, where, "valid YAML", problem) from None
    except yaml.YAMLError as exc:  # pragma: no cover - other PyYAML errors
        raise NetFileError(file, None, "valid YAML", str(exc).splitlines()[0]) from None
    if node is None:
        raise NetFileError(file, None, "a YAML mapping", "an empty document")
    doc = YamlDoc(None, file)
    constructor = yaml.SafeLoader(text)
    doc.data = _convert(node, (), doc, constructor)
    return doc


def _convert(node, path, doc, constructor):
    doc.lines[path] = node.start_mark.line + 1
    if isinstance(node, yaml.MappingNode):
        out = {}
        for knode, vnode in node.value:
            key = _convert(knode, path + ("<key>",), doc, constructor)
            if isinstance(key, (dict, list)):
                raise NetFileError(
                    doc.file, f"line {knode.start_mark.line + 1}", "a plain key", "a compound key"
                )
            if key in out:
                raise NetFileError(
                    doc.file,
                    f"line {knode.start_mark.line + 1}",
                    "each key once per mapping",
                    f"key {key!r} repeated",
                )
            out[key] = _convert(vnode, path + (key,), doc, constructor)
            doc.lines[path + (key,)] = knode.start_mark.line + 1
        doc.lines.pop(path + ("<key>",), None)
        return out
    if isinstance(node, yaml.SequenceNode):
        return [_convert(v, path + (i,), doc, constructor) for i, v in enumerate(node.value)]
    try:
        return constructor.construct_object(node, deep=True)
    except yaml.YAMLError as exc:
        raise NetFileError(
            doc.file, f"line {node.start_mark.line + 1}", "a valid scalar", str(exc).splitlines()[0]
        ) from None
