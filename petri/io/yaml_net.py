"""The YAML net schema (``robobk-net/1``), documented in ``docs/net-format.md``.

Examples
--------
>>> net = loads_yaml_net('''
... format: robobk-net/1
... name: toggle
... places:
...   - {name: idle}
...   - {name: busy}
... transitions:
...   - {name: flip, inputs: [idle], outputs: [busy]}
... initial: {idle: 1}
... ''')
>>> net.initial_marking
(1, 0)
>>> loads_yaml_net(dumps_yaml(net)) == net
True
"""

from __future__ import annotations

import math
from pathlib import Path

from .. import limits as L
from ..errors import NetFileError, NetValidationError
from ..net import Net, Place, Timeout, Transition
from ..yamlio import YamlDoc, load_yaml_text, type_name, yaml  # yamlio imports PyYAML faster

__all__ = ["FORMAT", "load_yaml_net", "loads_yaml_net", "dump_yaml", "dumps_yaml"]

FORMAT = "robobk-net/1"
_TOP = {"format", "name", "description", "places", "transitions", "initial"}
_PLACE = {"name", "description", "capacity", "action", "timeout"}
_TRANSITION = {"name", "label", "description", "inputs", "outputs", "inhibitors"}
_TIMEOUT = {"seconds", "signal"}


def load_yaml_net(path) -> Net:
    """Read a net from a YAML file (see :func:`loads_yaml_net`)."""
    from . import _read_text

    return loads_yaml_net(_read_text(Path(path)), str(path))


def loads_yaml_net(text: str, file: str | None = None) -> Net:
    """Parse a net in the ``robobk-net/1`` YAML schema.

    Raises
    ------
    NetFileError
        With the file, the line, what was expected and what was found.
    """
    doc = load_yaml_text(text, file)
    return _Reader(doc).net()


class _Reader:
    def __init__(self, doc: YamlDoc):
        self.doc = doc

    def fail(self, path, expected, found, cls=NetFileError):
        raise self.doc.error(path, expected, found, cls=cls)

    def mapping(self, value, path, allowed, what):
        if not isinstance(value, dict):
            self.fail(path, f"{what} as a mapping", type_name(value))
        for k in value:
            if k not in allowed:
                self.fail(path + (k,), f"{what} with keys among " + ", ".join(sorted(allowed)),
                          f"unknown key {k!r}")
        return value

    def string(self, value, path, what, optional=False):
        if value is None and optional:
            return None
        if isinstance(value, (int, float)) and not isinstance(value, bool) and what.endswith("name"):
            return str(value)  # a place called 1 is still a name
        if not isinstance(value, str) or (what.endswith("name") and not value.strip()):
            self.fail(path, f"{what} as a string", type_name(value))
        if what.endswith("name") or what.endswith("label"):
            L.check_name(value, self.doc.file, self.doc.where(path), what)
        return value

    def integer(self, value, path, what, minimum):
        if isinstance(value, bool) or not isinstance(value, int):
            self.fail(path, f"{what} as an integer", type_name(value))
        if value < minimum:
            kind = "a positive integer" if minimum == 1 else "a non-negative integer"
            self.fail(path, f"{what} as {kind}", str(value), cls=NetValidationError)
        if value > L.MAX_TOKENS:
            self.fail(path, f"{what} of at most {L.MAX_TOKENS}", str(value), cls=NetValidationError)
        return value

    def net(self) -> Net:
        d = self.mapping(self.doc.data, (), _TOP, "a net")
        fmt = d.get("format", FORMAT)
        if fmt != FORMAT:
            self.fail(("format",), f"format {FORMAT!r}", type_name(fmt))
        name = self.string(d.get("name", "net"), ("name",), "the net's name")
        desc = self.string(d.get("description", ""), ("description",), "a description") or ""
        if "places" not in d:
            self.fail((), "a 'places' list", "no 'places' key", cls=NetValidationError)
        places_raw = d["places"]
        if not isinstance(places_raw, list):
            self.fail(("places",), "a list of places", type_name(places_raw))
        if not places_raw:
            self.fail(("places",), "at least one place", "an empty list", cls=NetValidationError)
        places, pnames = [], {}
        for i, p in enumerate(places_raw):
            places.append(self.place(p, ("places", i), pnames))
        trans_raw = d.get("transitions", [])
        if not isinstance(trans_raw, list):
            self.fail(("transitions",), "a list of transitions", type_name(trans_raw))
        transitions, tnames = [], {}
        for i, t in enumerate(trans_raw):
            transitions.append(self.transition(t, ("transitions", i), pnames, tnames))
        init_raw = d.get("initial", {}) or {}
        if not isinstance(init_raw, dict):
            self.fail(("initial",), "the initial marking as a mapping {place: tokens}", type_name(init_raw))
        initial = {}
        for pname, k in init_raw.items():
            path = ("initial", pname)
            pname = str(pname)
            if pname not in pnames:
                self.fail(path, "a declared place in the initial marking",
                          f"unknown place {pname!r}", cls=NetValidationError)
            k = self.integer(k, path, f"the initial tokens of {pname!r}", 0)
            cap = places[pnames[pname]].capacity
            if cap is not None and k > cap:
                self.fail(path, f"at most {cap} token(s) in {pname!r} (its capacity)",
                          f"{k} tokens", cls=NetValidationError)
            initial[pname] = k
        try:
            return Net(name, places, transitions, initial, description=desc, source=self.doc.file)
        except NetValidationError as exc:  # pragma: no cover - the reader checks first
            raise NetValidationError(self.doc.file, exc.where, exc.expected, exc.found) from None

    def place(self, p, path, pnames) -> Place:
        p = self.mapping(p, path, _PLACE, "a place")
        if "name" not in p:
            self.fail(path, "a place with a 'name'", "no 'name' key")
        name = self.string(p["name"], path + ("name",), "a place name")
        if name in pnames:
            self.fail(path + ("name",), "unique place names",
                      f"place {name!r} declared twice", cls=NetValidationError)
        pnames[name] = len(pnames)
        cap = p.get("capacity")
        if cap is not None:
            cap = self.integer(cap, path + ("capacity",), f"the capacity of {name!r}", 1)
        timeout = None
        if p.get("timeout") is not None:
            tp = path + ("timeout",)
            t = self.mapping(p["timeout"], tp, _TIMEOUT, "a timeout")
            if set(t) != _TIMEOUT:
                self.fail(tp, "a timeout with 'seconds' and 'signal'", "keys " + ", ".join(sorted(t)))
            secs = t["seconds"]
            if (isinstance(secs, bool) or not isinstance(secs, (int, float)) or not math.isfinite(secs)
                    or secs <= 0):
                self.fail(tp + ("seconds",), "a positive, finite number of seconds", type_name(secs))
            timeout = Timeout(float(secs), self.string(t["signal"], tp + ("signal",), "a signal name"))
        return Place(
            name,
            capacity=cap,
            description=self.string(p.get("description", ""), path + ("description",), "a description") or "",
            action=self.string(p.get("action"), path + ("action",), "an action name", optional=True),
            timeout=timeout,
        )

    def arcs(self, raw, path, pnames, tname, kind):
        if raw is None:
            return {}
        out = {}
        if isinstance(raw, list):
            items = [(v, 1, path + (i,)) for i, v in enumerate(raw)]
        elif isinstance(raw, dict):
            items = [(k, v, path + (k,)) for k, v in raw.items()]
        else:
            self.fail(path, f"{kind} as a list of places or a mapping {{place: weight}}", type_name(raw))
        for pname, w, ipath in items:
            pname = self.string(pname, ipath, "a place name")
            if pname not in pnames:
                self.fail(ipath, f"a declared place in the {kind} of {tname!r}",
                          f"unknown place {pname!r}", cls=NetValidationError)
            if pname in out:
                self.fail(ipath, f"each place once in the {kind} of {tname!r}",
                          f"place {pname!r} repeated", cls=NetValidationError)
            out[pname] = self.integer(w, ipath, f"the weight of the arc {pname!r}–{tname!r}", 1)
        return out

    def transition(self, t, path, pnames, tnames) -> Transition:
        t = self.mapping(t, path, _TRANSITION, "a transition")
        if "name" not in t:
            self.fail(path, "a transition with a 'name'", "no 'name' key")
        name = self.string(t["name"], path + ("name",), "a transition name")
        if name in tnames:
            self.fail(path + ("name",), "unique transition names",
                      f"transition {name!r} declared twice", cls=NetValidationError)
        if name in pnames:
            self.fail(path + ("name",), "transition names distinct from place names",
                      f"{name!r} names both a place and a transition", cls=NetValidationError)
        tnames[name] = len(tnames)
        return Transition(
            name,
            label=self.string(t.get("label"), path + ("label",), "a signal label", optional=True),
            description=self.string(t.get("description", ""), path + ("description",), "a description") or "",
            inputs=self.arcs(t.get("inputs"), path + ("inputs",), pnames, name, "inputs"),
            outputs=self.arcs(t.get("outputs"), path + ("outputs",), pnames, name, "outputs"),
            inhibitors=self.arcs(t.get("inhibitors"), path + ("inhibitors",), pnames, name, "inhibitors"),
        )


def _arcs_out(arcs):
    if all(w == 1 for _, w in arcs):
        return [p for p, _ in arcs]
    return {p: w for p, w in arcs}


def to_data(net: Net) -> dict:
    """The plain-data form of ``net`` in the ``robobk-net/1`` schema."""
    places = []
    for p in net.places:
        d = {"name": p.name}
        if p.description:
            d["description"] = p.description
        if p.action is not None:
            d["action"] = p.action
        if p.capacity is not None:
            d["capacity"] = p.capacity
        if p.timeout is not None:
            d["timeout"] = {"seconds": p.timeout.seconds, "signal": p.timeout.signal}
        places.append(d)
    transitions = []
    for t in net.transitions:
        d = {"name": t.name}
        if t.label is not None:
            d["label"] = t.label
        if t.description:
            d["description"] = t.description
        for kind in ("inputs", "outputs", "inhibitors"):
            arcs = getattr(t, kind)
            if arcs or kind != "inhibitors":
                d[kind] = _arcs_out(arcs)
        transitions.append(d)
    out = {"format": FORMAT, "name": net.name}
    if net.description:
        out["description"] = net.description
    out["places"] = places
    out["transitions"] = transitions
    out["initial"] = dict(net.initial)
    return out


class _Dumper(yaml.SafeDumper):
    pass


def _repr_flow_list(dumper, data):
    flow = all(not isinstance(v, (dict, list)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


def _repr_dict(dumper, data):
    flow = bool(data) and all(isinstance(v, int) for v in data.values()) and len(data) <= 6
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow or None)


_Dumper.add_representer(list, _repr_flow_list)
_Dumper.add_representer(dict, _repr_dict)


def dumps_yaml(net: Net, header: str | None = None) -> str:
    """The net as YAML text in the ``robobk-net/1`` schema."""
    text = yaml.dump(to_data(net), Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100)
    if header:
        text = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines()) + text
    return text


def dump_yaml(net: Net, path, header: str | None = None) -> None:
    """Write the net to ``path`` as YAML."""
    Path(path).write_text(dumps_yaml(net, header), encoding="utf-8")
