"""Property files: named CTL properties of a net, declared as data.

Schema (``robobk-properties/1``, documented in ``docs/properties-format.md``)::

    format: robobk-properties/1
    net: feeding                 # optional: the name of the net it is meant for
    parameters: {portions: 3}    # optional: composition parameters (see compose files)
    properties:
      - id: P1
        text: One state at a time
        formula: AG (X0 + X1 + X2 == 1)
        invariant: [X0, X1, X2]  # optional: these places, weight 1 each, must form a P-invariant
      - id: T1
        text: The spoon leaves the face within 30 s
        formula: AG (X6 -> AF[0,30.1] !X6)   # timed (petri.tctl): tree ("timed", BoundedResponse)
    timing: {config: supervisor.yaml}  # optional: the configuration timing the net (relative)

A mistake names the file, the line, what was expected and what was found;
formulas are parsed against the net, so an unknown place is caught at load time.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from petri.ctl import CTLSyntaxError, parse
from petri.errors import NetFileError
from petri.tctl import is_timed, parse_timed
from petri.yamlio import load_yaml, type_name

__all__ = ["Property", "PropertySet", "load_properties"]

FORMAT = "robobk-properties/1"
KEYS = {"id", "text", "formula", "invariant"}


@dataclass(frozen=True)
class Property:
    """One property: ``id`` (``P1``), a sentence, a CTL formula (text and tree)."""

    id: str
    text: str
    formula: str
    tree: tuple
    invariant: tuple = ()
    line: int | None = None


@dataclass(frozen=True)
class PropertySet:
    file: str | None
    net: str | None
    properties: tuple = ()
    parameters: dict = field(default_factory=dict)
    description: str = ""
    timing: dict = field(default_factory=dict)


def load_properties(path, net) -> PropertySet:
    """Load and validate a property file against ``net``.

    Raises
    ------
    NetFileError
        Naming the file and line of the first mistake (unknown key, missing
        id, duplicate id, a formula that does not parse or names an unknown
        place or signal).
    """
    doc = load_yaml(path)
    data = doc.data
    if not isinstance(data, dict):
        raise doc.error((), "a mapping with 'format' and 'properties'", type_name(data))
    unknown = set(data) - {"format", "net", "description", "properties", "parameters", "timing"}
    if unknown:
        k = sorted(unknown, key=str)[0]
        raise doc.error((k,), "one of format, net, description, parameters, properties, timing",
                        f"unknown key {k!r}")
    timing = _timing(doc, data.get("timing"))
    if data.get("format") != FORMAT:
        raise doc.error(("format",), f"format: {FORMAT}", repr(data.get("format")))
    props = data.get("properties")
    if not isinstance(props, list) or not props:
        raise doc.error(("properties",), "a non-empty list of properties", type_name(props))
    params = data.get("parameters") or {}
    if not isinstance(params, dict):
        raise doc.error(("parameters",), "a mapping of parameter names to integers", type_name(params))
    out, seen = [], set()
    for i, p in enumerate(props):
        path_i = ("properties", i)
        if not isinstance(p, dict):
            raise doc.error(path_i, "a mapping with id, text and formula", type_name(p))
        extra = set(p) - KEYS
        if extra:
            k = sorted(extra, key=str)[0]
            raise doc.error(path_i + (k,), "one of id, text, formula, invariant", f"unknown key {k!r}")
        for k in ("id", "text", "formula"):
            if not isinstance(p.get(k), str) or not p.get(k).strip():
                raise doc.error(path_i + (k,), f"a non-empty string for {k!r}",
                                "nothing" if k not in p else type_name(p[k]))
        pid = p["id"]
        if pid in seen:
            raise doc.error(path_i + ("id",), "each property id once", f"{pid!r} repeated")
        seen.add(pid)
        timed = is_timed(p["formula"])
        try:
            tree = (("timed", parse_timed(p["formula"], net.place_names, net.labels)) if timed
                    else parse(p["formula"], net))
        except CTLSyntaxError as exc:
            what = "a timed" if timed else "a CTL"
            raise NetFileError(doc.file, doc.where(path_i + ("formula",)),
                               f"{what} formula over the places and signals of net {net.name!r}",
                               str(exc)) from None
        inv = p.get("invariant")
        inv = () if inv is None else inv          # "invariant:" with no value: none
        if inv != ():
            if not isinstance(inv, list) or not all(isinstance(x, str) for x in inv):
                raise doc.error(path_i + ("invariant",), "a list of place names", type_name(inv))
            bad = [x for x in inv if x not in net.place_index]
            if bad:
                raise doc.error(path_i + ("invariant",), f"places of net {net.name!r}",
                                f"unknown place {bad[0]!r}")
        out.append(Property(pid, p["text"].strip(), p["formula"], tree, tuple(inv),
                            doc.line(path_i)))
    return PropertySet(doc.file, data.get("net"), tuple(out), dict(params),
                       data.get("description", ""), timing)


def _timing(doc, t) -> dict:
    """``timing: {config: FILE}``: the supervisor configuration that times the net's timed
    properties, relative to the property file (``docs/properties-format.md``)."""
    if t is None:
        return {}
    if not isinstance(t, dict) or set(t) - {"config"} or not isinstance(t.get("config"), str) \
            or not t["config"].strip():
        raise doc.error(("timing",), "a mapping {config: FILE} naming a supervisor configuration",
                        type_name(t) if not isinstance(t, dict) else repr(sorted(t, key=str)))
    from pathlib import Path

    base = Path(doc.file).parent if doc.file else Path(".")
    # the file is read (and a missing one refused) when a timed property is checked
    return {"config": str(base / t["config"]), "where": doc.where(("timing", "config"))}
