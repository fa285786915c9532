"""Typed data files: dataclasses validated by pydantic, with errors located in the YAML.

A robot data file (scenario, poses, person script, hardware options,
supervisor configuration, limits) is declared as a dataclass with defaults:
the dataclass *is* the file's model.  :func:`load_dataclass` validates it
with pydantic v2 (strict types, unknown keys refused, every number finite,
the ranges its fields declare with ``Annotated[float, Field(gt=0, le=…)]``,
then its ``__post_init__``) and turns the first error into a
:class:`DataFileError` naming the file, the line and key, what was expected
and what was found.  Nothing is half-loaded: the result exists only when
every field checked out.

Examples
--------
>>> from dataclasses import dataclass, field
>>> @dataclass(frozen=True)
... class Bowl:
...     position: tuple[float, float, float] = (0.2, 0.0, 0.0)
...     portions: int = 10
>>> from petri.yamlio import load_yaml_text
>>> load_dataclass(Bowl, load_yaml_text("portions: 5\\n"))
Bowl(position=(0.2, 0.0, 0.0), portions=5)
>>> load_dataclass(Bowl, load_yaml_text("position: [0, .nan, 0]\\n", "b.yaml"))
Traceback (most recent call last):
...
robobk.errors.DataFileError: b.yaml, line 1 (position.1): expected a finite number, found number nan
"""

from __future__ import annotations

import dataclasses
import functools
import json
import math
import types
import typing
from typing import Annotated, Any, Literal, Union, get_args, get_origin, get_type_hints

import pydantic
from pydantic import ConfigDict, TypeAdapter

from petri.errors import NetFileError
from petri.limits import excerpt
from petri.yamlio import YamlDoc, load_yaml, type_name

from ..errors import DataFileError

__all__ = ["load_dataclass", "load_data_yaml", "from_data", "to_data", "data_error",
           "MAX_DATA_BYTES", "MAX_DATA_NODES"]

#: A robot data file is a few kilobytes (the largest shipped one, the supervisor file, is
#: under 6 KB): anything past these is refused before it is parsed, or while it is composed,
#: never after a node tree of millions of values exists (a 16 MB list would take GBs).
MAX_DATA_BYTES = 1024 * 1024
MAX_DATA_NODES = 20_000

#: Every model: unknown keys refused, no NaN or infinity, no coercion of types.
MODEL_CONFIG = ConfigDict(extra="forbid", allow_inf_nan=False, strict=True)


def load_data_yaml(path) -> YamlDoc:
    """Read a robot data file as a :class:`YamlDoc`.

    A missing file or one that is not YAML raises :class:`DataFileError`
    (file, line, expected, found), like every later check of its content; so does a file
    past :data:`MAX_DATA_BYTES` or :data:`MAX_DATA_NODES`, and YAML 1.1's surprises
    (``1:00``, ``0755``, ``1_000``, ``yes``/``no``/``on``/``off``: see
    :func:`petri.yamlio.load_yaml_text`).  Every robot data file is read here.
    """
    try:
        return load_yaml(path, max_bytes=MAX_DATA_BYTES, max_nodes=MAX_DATA_NODES)
    except NetFileError as exc:
        if isinstance(exc, DataFileError):
            raise
        raise DataFileError(exc.file, exc.where, exc.expected, exc.found) from None


def load_dataclass(cls, source, key_path: tuple = ()):
    """Build ``cls`` from a YAML file path, a :class:`YamlDoc`, or plain data.

    Parameters
    ----------
    cls : dataclass type
    source : str, Path, YamlDoc or dict
    key_path : tuple
        Where in the document the object lives (``("scenario",)``); empty for
        the whole document.

    Raises
    ------
    DataFileError
        Naming file, line, what was expected and what was found.
    """
    if isinstance(source, YamlDoc):
        doc = source
    elif isinstance(source, (dict, list)) or source is None:
        doc = YamlDoc(source, None)
    else:
        doc = load_data_yaml(source)
    data = doc.data
    for k in key_path:
        if not isinstance(data, dict) or k not in data:
            raise _err(doc, key_path, f"a key {k!r}", "no such key")
        data = data[k]
    return _validate(cls, data, doc, tuple(key_path))


def from_data(cls, data):
    """Build ``cls`` from plain Python data (no file positions)."""
    return load_dataclass(cls, YamlDoc(data, None))


def to_data(obj):
    """The plain-data (YAML-ready) form of a dataclass instance."""
    if dataclasses.is_dataclass(obj):
        return {f.name: to_data(getattr(obj, f.name)) for f in dataclasses.fields(obj)}
    if isinstance(obj, (list, tuple)):
        return [to_data(v) for v in obj]
    if isinstance(obj, dict):
        return {k: to_data(v) for k, v in obj.items()}
    return obj


def data_error(doc: YamlDoc, path, expected, found) -> DataFileError:
    """A :class:`DataFileError` at key ``path`` of ``doc`` (line and key named)."""
    return DataFileError(doc.file, _where(doc, tuple(path)), expected, found)


_err = data_error


def _where(doc, path):
    line = doc.line(path) if doc.lines else None
    keys = ".".join(str(p) for p in path)
    if line is None:
        return f"key {keys}" if keys else None
    return f"line {line}" + (f" ({keys})" if keys else "")


# ---------------------------------------------------------------- pydantic
def _configure(tp, seen=None) -> None:
    """Give every dataclass reachable from ``tp`` the strict model configuration."""
    seen = set() if seen is None else seen
    if id(tp) in seen:
        return
    seen.add(id(tp))
    if dataclasses.is_dataclass(tp) and isinstance(tp, type):
        if "__pydantic_config__" not in tp.__dict__:
            tp.__pydantic_config__ = MODEL_CONFIG
        for hint in get_type_hints(tp, include_extras=True).values():
            _configure(hint, seen)
        return
    for a in get_args(tp):
        _configure(a, seen)


@functools.lru_cache(maxsize=None)
def _adapter(cls) -> TypeAdapter:
    _configure(cls)
    return TypeAdapter(cls)


def _non_finite(value, path):
    """The key path of the first NaN or infinity in plain data (``None``: all finite)."""
    stack = [(value, path)]
    while stack:
        v, p = stack.pop()
        if isinstance(v, float) and not math.isfinite(v):
            return p
        if isinstance(v, dict):
            stack.extend((x, p + (k,)) for k, x in reversed(list(v.items())))
        elif isinstance(v, list):
            stack.extend((x, p + (i,)) for i, x in reversed(list(enumerate(v))))
    return None


def _validate(cls, data, doc, path):
    bad = _non_finite(data, path)
    if bad is not None:
        raise _err(doc, bad, "a finite number", type_name(_at(doc.data, bad)))
    try:
        text = json.dumps(data)
    except (TypeError, ValueError):
        raise _err(doc, path, "plain YAML values (numbers, strings, lists, mappings)",
                   "a value of another type (a date?)") from None
    try:
        return _adapter(cls).validate_json(text)
    except pydantic.ValidationError as exc:
        raise _translate(cls, exc, doc, path) from None


def _at(data, path):
    for k in path:
        data = data[k]
    return data


def _resolve(tp, loc):
    """The declared type at ``loc`` inside ``tp`` (``Any`` when unknown)."""
    for k in loc:
        tp = _unwrap(tp)
        if dataclasses.is_dataclass(tp):
            tp = get_type_hints(tp, include_extras=True).get(k, Any)
        elif get_origin(tp) in (list, tuple, dict):
            args = get_args(tp)
            if get_origin(tp) is dict:
                tp = args[1] if args else Any
            elif get_origin(tp) is tuple and not (len(args) == 2 and args[1] is Ellipsis):
                tp = args[k] if isinstance(k, int) and k < len(args) else Any
            else:
                tp = args[0] if args else Any
        else:
            return Any
    return _unwrap(tp)


def _unwrap(tp):
    while True:
        if get_origin(tp) is Annotated:
            tp = get_args(tp)[0]
        elif get_origin(tp) in (Union, types.UnionType):
            args = [a for a in get_args(tp) if a is not type(None)]
            if len(args) != 1:
                return tp
            tp = args[0]
        else:
            return tp


_EXPECTED = {
    "float_type": "a number", "float_parsing": "a number", "int_type": "an integer",
    "int_from_float": "an integer", "int_parsing": "an integer", "bool_type": "true or false",
    "bool_parsing": "true or false", "string_type": "a string", "list_type": "a list",
    "tuple_type": "a list", "dict_type": "a mapping", "dataclass_type": "a mapping",
    "dataclass_exact_type": "a mapping", "model_type": "a mapping", "finite_number": "a finite number",
}


def _translate(cls, exc, doc, base) -> DataFileError:
    e = exc.errors(include_url=False)[0]
    loc = tuple(e["loc"])
    typ, ctx, inp = e["type"], e.get("ctx") or {}, e.get("input")
    path = base + loc
    if typ in ("extra_forbidden", "unexpected_keyword_argument"):
        owner = _resolve(cls, loc[:-1])
        keys = sorted(f.name for f in dataclasses.fields(owner)) if dataclasses.is_dataclass(owner) else []
        return _err(doc, path, "one of the keys " + ", ".join(keys) if keys else "a known key",
                    f"unknown key {excerpt(loc[-1])}")
    if typ == "missing":
        parent = _resolve(cls, loc[:-1])
        if get_origin(parent) is tuple and isinstance(loc[-1], int):
            n = len(get_args(parent))
            return _err(doc, base + loc[:-1], f"a list of {n} values", f"{len(inp)} values")
        return _err(doc, base + loc[:-1], f"the required key {loc[-1]!r}", "no such key")
    if typ == "too_long" or typ == "too_short":
        parent = _resolve(cls, loc)
        if get_origin(parent) is tuple and get_args(parent)[-1:] != (Ellipsis,):
            return _err(doc, path, f"a list of {len(get_args(parent))} values",
                        f"{ctx.get('actual_length', len(inp) if isinstance(inp, list) else '?')} values")
        return _err(doc, path, e["msg"].replace("Input should", "a list that should")
                    .replace("List should", "a list that should"), type_name(inp))
    if typ == "literal_error":
        choices = get_args(_resolve(cls, loc))
        return _err(doc, path, "one of " + ", ".join(map(repr, choices)), type_name(inp))
    if typ in ("value_error", "assertion_error"):
        owner = _resolve(cls, loc)
        name = getattr(owner, "__name__", "value")
        msg = e["msg"].removeprefix("Value error, ").removeprefix("Assertion failed, ")
        return _err(doc, path, f"a valid {name}", excerpt(msg, 200)[1:-1])
    if typ in _EXPECTED:
        return _err(doc, path, _EXPECTED[typ], type_name(inp))
    bounds = {"greater_than": "more than {gt}", "greater_than_equal": "at least {ge}",
              "less_than": "less than {lt}", "less_than_equal": "at most {le}"}
    if typ in bounds:
        nums = {k: f"{v:g}" if isinstance(v, float) else v for k, v in ctx.items()}
        return _err(doc, path, "a number " + bounds[typ].format(**nums), type_name(inp))
    return _err(doc, path, e["msg"].replace("Input should be ", ""), type_name(inp))
