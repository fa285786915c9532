"""Net file formats: our YAML schema, PNML (ISO/IEC 15909-2 P/T nets) and Graphviz DOT.

:func:`load_net` picks the reader from the file's content (an XML document
starting with ``<pnml`` or ``<?xml`` is PNML, anything else YAML).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import NetFileError
from ..limits import read_bounded

__all__ = [
    "load_net", "save_net",
    "load_yaml_net", "loads_yaml_net", "dump_yaml", "dumps_yaml",
    "load_pnml", "loads_pnml", "dump_pnml", "dumps_pnml",
    "to_dot",
]

# Each format's module is imported on first use: a PNML file needs no YAML parser, a YAML
# file no XML parser (part of what makes a small ``robobk check`` start in milliseconds).
_LAZY = {"load_yaml_net": "yaml_net", "loads_yaml_net": "yaml_net", "dump_yaml": "yaml_net",
         "dumps_yaml": "yaml_net", "load_pnml": "pnml", "loads_pnml": "pnml", "dump_pnml": "pnml",
         "dumps_pnml": "pnml", "to_dot": "dot"}


def __getattr__(name):
    if name in _LAZY:
        import importlib

        return getattr(importlib.import_module(f".{_LAZY[name]}", __name__), name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _read_text(path: Path) -> str:
    data = read_bounded(path, "a net file")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise NetFileError(str(path), f"byte {exc.start}", "UTF-8 text (YAML or PNML)",
                           "bytes that are not UTF-8") from None


def load_net(path):
    """Load a net from a YAML (``.yaml``/``.yml``) or PNML (``.pnml``/``.xml``) file.

    Raises
    ------
    NetFileError
        Naming the file, the line (YAML) or element id (PNML), what was
        expected and what was found.
    """
    path = Path(path)
    text = _read_text(path)
    head = text.lstrip()[:200].lower()
    suffix = path.suffix.lower()
    if suffix in (".pnml", ".xml") or head.startswith("<?xml") or head.startswith("<pnml"):
        from .pnml import loads_pnml

        return loads_pnml(text, str(path))
    from .yaml_net import loads_yaml_net

    return loads_yaml_net(text, str(path))


def save_net(net, path) -> None:
    """Write ``net`` as PNML, DOT or YAML according to the file's suffix.

    Raises
    ------
    NetFileError
        For a suffix that is none of ``.pnml``/``.xml``, ``.dot``, ``.yaml``/``.yml``.
    """
    path = Path(path)
    suffix = path.suffix.lower()
    if suffix in (".pnml", ".xml"):
        from .pnml import dump_pnml

        dump_pnml(net, path)
    elif suffix == ".dot":
        from .dot import to_dot

        path.write_text(to_dot(net), encoding="utf-8")
    elif suffix in (".yaml", ".yml"):
        from .yaml_net import dump_yaml

        dump_yaml(net, path)
    else:
        raise NetFileError(str(path), None, "an output file ending in .yaml, .yml, .pnml, .xml or .dot",
                           f"suffix {suffix!r}" if suffix else "no suffix")
