"""PNML (ISO/IEC 15909-2) import and export for place/transition nets.

Reads the Model Checking Contest's files: namespaces, nested pages,
reference nodes, names, ``initialMarking`` and arc ``inscription``.  Place and
transition names in the :class:`~petri.Net` are the PNML element ids (the
contest's property files refer to ids); a ``<name>`` that differs from its id
becomes the description.  What P/T PNML cannot say (capacities, inhibitor
arcs, signal labels, place actions) travels in a ``<toolspecific
tool="robobk">`` element, and inhibitor arcs also carry the customary
``<type value="inhibitor"/>``.

Examples
--------
>>> from petri import Net, Place, Transition
>>> net = Net("n", [Place("a"), Place("b")],
...           [Transition("t", inputs={"a": 2}, outputs={"b": 1})], initial={"a": 2})
>>> loads_pnml(dumps_pnml(net)) == net
True
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
import math
from pathlib import Path

from .. import limits as L
from ..errors import NetFileError, NetValidationError
from ..net import Net, Place, Timeout, Transition

__all__ = ["load_pnml", "loads_pnml", "dump_pnml", "dumps_pnml", "PNML_NS", "PTNET_TYPE"]

PNML_NS = "http://www.pnml.org/version-2009/grammar/pnml"
PTNET_TYPE = "http://www.pnml.org/version-2009/grammar/ptnet"
TOOL = "robobk"
TOOL_VERSION = "1"


class _LocalNames(dict):
    """Tag -> local name (``{ns}place`` -> ``place``), each tag split once per document."""

    def __missing__(self, tag):
        name = self[tag] = tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""
        return name


def _local(tag: str) -> str:
    return tag.rsplit("}", 1)[-1] if isinstance(tag, str) else ""


def _children(el, name):
    return [c for c in el if _local(c.tag) == name]


def _child(el, name):
    for c in el:
        if _local(c.tag) == name:
            return c
    return None


def _parts(el, local):
    """One pass over ``el``'s children: the first child of each local name, and the
    ``<toolspecific tool="robobk">`` values (what :func:`_child` and :func:`_tool` give)."""
    first, tool = {}, None
    for c in el:
        name = local[c.tag]
        if name not in first:
            first[name] = c
        if name == "toolspecific" and c.get("tool") == TOOL:
            if tool is None:
                tool = {}
            for v in c:
                tool[_local(v.tag)] = (v.text or "").strip() if v.get("value") is None else v.get("value")
    return first, tool or {}


def _text(first, name):
    """The ``<name><text>…</text></name>`` value among :func:`_parts`' children, or None."""
    c = first.get(name)
    if c is None:
        return None
    t = _child(c, "text")
    if t is None or t.text is None:
        return None
    return t.text.strip()


def _count(text, file, where, what, minimum):
    """:func:`petri.limits.parse_int` within ``minimum..MAX_TOKENS``; plain digits (every
    contest file) are read without building the message's place (``where()``)."""
    if text.isascii() and text.isdigit() and len(text) <= L.MAX_INT_DIGITS:
        k = int(text)
        if minimum <= k <= L.MAX_TOKENS:
            return k
    return L.parse_int(text, file, where(), what, minimum, L.MAX_TOKENS)


def load_pnml(path) -> Net:
    """Read a P/T net from a PNML file (see :func:`loads_pnml`)."""
    from . import _read_text

    return loads_pnml(_read_text(Path(path)), str(path))


def loads_pnml(text: str, file: str | None = None) -> Net:
    """Parse a P/T net from PNML text.

    Raises
    ------
    NetFileError
        Naming the file and the element id, what was expected and what was found.
    """

    def fail(where, expected, found, cls=NetFileError):
        raise cls(file, where, expected, found)

    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        line, col = exc.position
        fail(f"line {line}, column {col}", "well-formed XML (PNML)", str(exc).split(":")[0])
    if _local(root.tag) != "pnml":
        fail("root element", "a <pnml> root element", f"<{_local(root.tag)}>")
    nets = _children(root, "net")
    if not nets:
        fail("root element", "a <net> element inside <pnml>", "none")
    if len(nets) > 1:
        fail("root element", "exactly one <net>", f"{len(nets)} nets")
    netel = nets[0]
    net_id = netel.get("id") or "net"
    ntype = netel.get("type", PTNET_TYPE)
    if not ntype.rstrip("/").endswith("ptnet"):
        fail(f"element {net_id!r}", "a place/transition net (type …/ptnet)", f"type {ntype!r}")

    nodes: dict[str, tuple[str, ET.Element]] = {}
    refs: dict[str, tuple[str, str]] = {}
    arcs: list[ET.Element] = []
    order: list[str] = []

    def walk(top):
        # iterative (document order kept), so that pages nested thousands deep end with a
        # message, not a RecursionError
        stack = [iter(top)]
        while stack:
            el = next(stack[-1], None)
            if el is None:
                stack.pop()
                continue
            kind = local[el.tag]
            if kind not in ("place", "transition", "referencePlace", "referenceTransition", "arc", "page"):
                continue
            eid = el.get("id")
            if not eid:
                fail(f"a <{kind}> in {net_id!r}", "an 'id' attribute", "none")
            if eid in nodes or eid in refs or (kind != "page" and eid in _ids):
                fail(f"element {L.excerpt(eid)}", "unique element ids", f"id {L.excerpt(eid)} used twice",
                     cls=NetValidationError)
            _ids.add(eid)
            if kind == "page":
                if len(stack) >= L.MAX_NESTING:
                    fail(f"element {L.excerpt(eid)}", f"pages nested at most {L.MAX_NESTING} deep",
                         "deeper pages")
                stack.append(iter(el))
            elif kind == "arc":
                arcs.append(el)
            elif kind.startswith("reference"):
                refs[eid] = (kind, el.get("ref") or "")
            else:
                nodes[eid] = (kind, el)
                order.append(eid)

    _ids: set[str] = set()
    local = _LocalNames()
    walk(netel)

    def resolve(eid, where):
        seen = set()
        while eid in refs:
            if eid in seen:
                fail(where, "reference nodes that end at a place or transition", f"a cycle through {eid!r}")
            seen.add(eid)
            eid = refs[eid][1]
        if eid not in nodes:
            fail(where, "an arc end naming a declared place or transition", f"unknown node {eid!r}",
                 cls=NetValidationError)
        return eid

    places, transitions = [], []
    initial = {}
    tool_t = {}
    for eid in order:
        kind, el = nodes[eid]
        first, tool = _parts(el, local)
        name = _text(first, "name")
        desc = tool.get("description")
        if desc is None:
            desc = name if name is not None and name != eid else ""
        if kind == "place":
            im = _text(first, "initialMarking")
            if im:
                k = _count(im, file, lambda: f"element {L.excerpt(eid)}", "an initialMarking", 0)
                if k:
                    initial[eid] = k
            cap = None
            if "capacity" in tool:
                cap = L.parse_int(tool["capacity"], file, f"element {L.excerpt(eid)}", "a capacity",
                                  1, L.MAX_TOKENS)
                if initial.get(eid, 0) > cap:
                    fail(f"element {eid!r}", f"an initialMarking within the capacity {cap}",
                         str(initial[eid]), cls=NetValidationError)
            timeout = None
            if "timeout_seconds" in tool:
                try:
                    secs = float(tool["timeout_seconds"])
                except ValueError:
                    secs = float("nan")
                if not (math.isfinite(secs) and secs > 0):
                    fail(f"element {L.excerpt(eid)}", "a positive, finite timeout_seconds",
                         L.excerpt(tool["timeout_seconds"]))
                timeout = Timeout(secs, tool.get("timeout_signal", ""))
            places.append(Place(eid, capacity=cap, description=desc, action=tool.get("action"),
                                timeout=timeout))
        else:
            tool_t[eid] = (tool.get("label"), desc)
            transitions.append(eid)

    if not places:
        fail(f"element {net_id!r}", "a net with at least one place", "no places", cls=NetValidationError)

    ins = {t: {} for t in transitions}
    outs = {t: {} for t in transitions}
    inh = {t: {} for t in transitions}
    for a in arcs:
        aid = a.get("id")
        src = resolve(a.get("source") or "", f"element {aid!r}")
        dst = resolve(a.get("target") or "", f"element {aid!r}")
        ks, kd = nodes[src][0], nodes[dst][0]
        if ks == kd:
            fail(f"element {aid!r}", "an arc between a place and a transition",
                 f"an arc from {ks} {src!r} to {kd} {dst!r}", cls=NetValidationError)
        first, tool = _parts(a, local)
        w_text = _text(first, "inscription")
        w = 1
        if w_text is not None:
            w = _count(w_text, file, lambda: f"element {L.excerpt(aid)}", "an arc weight (inscription)", 1)
        atype = _arc_type(first, tool)
        if atype not in ("normal", "inhibitor"):
            fail(f"element {L.excerpt(aid)}", "a normal or an inhibitor arc (P/T nets have no other kind)",
                 f"arc type {L.excerpt(atype)}")
        if atype == "inhibitor":
            if ks != "place":
                fail(f"element {aid!r}", "an inhibitor arc from a place to a transition",
                     f"one from {src!r} to {dst!r}", cls=NetValidationError)
            inh[dst][src] = inh[dst].get(src, 0) + w
        elif ks == "place":
            ins[dst][src] = ins[dst].get(src, 0) + w
        else:
            outs[src][dst] = outs[src].get(dst, 0) + w

    trs = [Transition(t, label=tool_t[t][0], description=tool_t[t][1],
                      inputs=ins[t], outputs=outs[t], inhibitors=inh[t]) for t in transitions]
    net_tool = _tool(netel)
    net_name = net_id
    try:
        return Net(net_name, places, trs, initial, description=net_tool.get("description", ""),
                   source=file)
    except NetValidationError as exc:
        raise NetValidationError(file, exc.where, exc.expected, exc.found) from None


def _tool(el) -> dict[str, str]:
    out = {}
    for ts in _children(el, "toolspecific"):
        if ts.get("tool") != TOOL:
            continue
        for c in ts:
            out[_local(c.tag)] = (c.text or "").strip() if c.get("value") is None else c.get("value")
    return out


def _arc_type(first, tool) -> str:
    t = first.get("type")
    if t is not None:
        v = t.get("value")
        if v is None:
            tt = _child(t, "text")
            v = tt.text if tt is not None else ""
        return (v or "normal").strip().lower()
    return tool.get("type", "normal").lower()


def dumps_pnml(net: Net) -> str:
    """The net as a PNML document (P/T net type), UTF-8 text."""
    ET.register_namespace("", PNML_NS)
    q = lambda tag: f"{{{PNML_NS}}}{tag}"  # noqa: E731
    root = ET.Element(q("pnml"))
    netel = ET.SubElement(root, q("net"), id=net.name, type=PTNET_TYPE)
    _name(netel, q, net.name)
    if net.description:
        _toolspecific(netel, q, {"description": net.description})
    taken = set(net.place_names) | set(net.transition_names)

    def fresh(stem):
        ident = stem
        while ident in taken:
            ident += "_"
        taken.add(ident)
        return ident

    page = ET.SubElement(netel, q("page"), id=fresh("page0"))
    for p in net.places:
        el = ET.SubElement(page, q("place"), id=p.name)
        _name(el, q, p.name)
        k = net.initial.get(p.name, 0)
        if k:
            im = ET.SubElement(el, q("initialMarking"))
            ET.SubElement(im, q("text")).text = str(k)
        extra = {}
        if p.description:
            extra["description"] = p.description
        if p.capacity is not None:
            extra["capacity"] = str(p.capacity)
        if p.action is not None:
            extra["action"] = p.action
        if p.timeout is not None:
            extra["timeout_seconds"] = repr(p.timeout.seconds)
            extra["timeout_signal"] = p.timeout.signal
        if extra:
            _toolspecific(el, q, extra)
    for t in net.transitions:
        el = ET.SubElement(page, q("transition"), id=t.name)
        _name(el, q, t.name)
        extra = {}
        if t.label is not None:
            extra["label"] = t.label
        if t.description:
            extra["description"] = t.description
        if extra:
            _toolspecific(el, q, extra)
    n = 0
    for t in net.transitions:
        for kind, arcs in (("in", t.inputs), ("out", t.outputs), ("inh", t.inhibitors)):
            for p, w in arcs:
                n += 1
                src, dst = (t.name, p) if kind == "out" else (p, t.name)
                a = ET.SubElement(page, q("arc"), id=fresh(f"a{n}"), source=src, target=dst)
                if w != 1:
                    ins = ET.SubElement(a, q("inscription"))
                    ET.SubElement(ins, q("text")).text = str(w)
                if kind == "inh":
                    ET.SubElement(a, q("type"), value="inhibitor")
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _name(el, q, text):
    n = ET.SubElement(el, q("name"))
    ET.SubElement(n, q("text")).text = text


def _toolspecific(el, q, values: dict):
    ts = ET.SubElement(el, q("toolspecific"), tool=TOOL, version=TOOL_VERSION)
    for k, v in values.items():
        ET.SubElement(ts, q(k)).text = v


def dump_pnml(net: Net, path) -> None:
    """Write the net to ``path`` as PNML."""
    Path(path).write_text(dumps_pnml(net), encoding="utf-8")
