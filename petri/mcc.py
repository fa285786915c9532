"""The Model Checking Contest's property files and answers.

Reads ``ReachabilityDeadlock.xml``, ``UpperBounds.xml``,
``ReachabilityCardinality.xml``, ``ReachabilityFireability.xml``,
``CTLCardinality.xml`` and ``CTLFireability.xml`` (the contest's
``property-set`` format) into :mod:`petri.ctl` formula trees, and writes
answers as the contest expects them::

    FORMULA <id> TRUE|FALSE TECHNIQUES EXPLICIT
    FORMULA <id> <bound> TECHNIQUES EXPLICIT          (UpperBounds)
    STATE_SPACE STATES <n> TECHNIQUES EXPLICIT         (StateSpace)

Examples
--------
>>> xml = '''<property-set xmlns="http://mcc.lip6.fr/"><property><id>d-0</id>
... <formula><exists-path><finally><deadlock/></finally></exists-path></formula>
... </property></property-set>'''
>>> [(p.id, p.kind) for p in loads_properties(xml)]
[('d-0', 'bool')]
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from dataclasses import dataclass
from pathlib import Path

from . import limits as L
from .errors import NetFileError

__all__ = ["MccProperty", "load_properties", "loads_properties", "answer", "state_space_lines",
           "EXAMINATIONS", "TECHNIQUES"]

TECHNIQUES = "TECHNIQUES EXPLICIT SEQUENTIAL_PROCESSING"
EXAMINATIONS = ("ReachabilityDeadlock", "UpperBounds", "ReachabilityCardinality",
                "ReachabilityFireability", "CTLCardinality", "CTLFireability")


@dataclass(frozen=True)
class MccProperty:
    """One contest property: ``kind`` is ``"bool"`` (a CTL tree) or ``"bound"`` (places)."""

    id: str
    kind: str
    formula: object


def _local(tag):
    return tag.rsplit("}", 1)[-1]


def _kids(el):
    return [c for c in el if isinstance(c.tag, str)]


_ARITY = {"negation": 1, "implication": 2, "equivalence": 2, "exclusive-disjunction": 2}


def _balanced(op, items):
    if len(items) == 1:
        return items[0]
    mid = len(items) // 2
    return (op, _balanced(op, items[:mid]), _balanced(op, items[mid:]))


class _Reader:
    def __init__(self, file):
        self.file = file
        self.depth = 0

    def fail(self, el, expected):
        raise NetFileError(self.file, f"element <{_local(el.tag)}>", expected,
                           f"<{_local(el.tag)}> with {len(_kids(el))} child element(s)")

    def one(self, el):
        k = _kids(el)
        if len(k) != 1:
            self.fail(el, "exactly one child element")
        return k[0]

    def state(self, el):
        self.depth += 1
        if self.depth > L.MAX_FORMULA_DEPTH:
            raise NetFileError(self.file, f"element <{_local(el.tag)}>",
                               f"formulas nested at most {L.MAX_FORMULA_DEPTH} deep", "deeper nesting")
        try:
            return self._state(el)
        finally:
            self.depth -= 1

    def _state(self, el):
        t = _local(el.tag)
        k = _kids(el)
        if t in _ARITY and len(k) != _ARITY[t]:
            self.fail(el, f"{_ARITY[t]} operand(s)")
        if t == "true":
            return ("true",)
        if t == "false":
            return ("false",)
        if t == "deadlock":
            return ("deadlock",)
        if t == "negation":
            return ("not", self.state(self.one(el)))
        if t in ("conjunction", "disjunction"):
            if not k:
                self.fail(el, "at least one operand")
            # a balanced tree: a conjunction of thousands of operands stays shallow
            return _balanced("and" if t == "conjunction" else "or", [self.state(c) for c in k])
        if t == "implication":
            return ("imp", self.state(k[0]), self.state(k[1]))
        if t == "equivalence":
            a, b = self.state(k[0]), self.state(k[1])
            return ("or", ("and", a, b), ("and", ("not", a), ("not", b)))
        if t == "exclusive-disjunction":
            a, b = self.state(k[0]), self.state(k[1])
            return ("or", ("and", a, ("not", b)), ("and", ("not", a), b))
        if t == "is-fireable":
            names = tuple((c.text or "").strip() for c in k)
            return ("enabled", names) if names else ("false",)
        if t in ("integer-le", "integer-ge", "integer-eq", "integer-lt", "integer-gt", "integer-ne"):
            if len(k) != 2:
                self.fail(el, "two integer expressions")
            op = {"le": "<=", "ge": ">=", "eq": "==", "lt": "<", "gt": ">", "ne": "!="}[t[8:]]
            return ("cmp", self.expr(k[0]), op, self.expr(k[1]))
        if t in ("all-paths", "exists-path"):
            return self.path(el, "A" if t == "all-paths" else "E")
        self.fail(el, "a state formula element")

    def expr(self, el):
        t = _local(el.tag)
        if t == "integer-constant":
            return ((), L.parse_int(el.text or "", self.file, "element <integer-constant>",
                                    "an integer constant"))
        if t == "tokens-count":
            return (tuple((1, (c.text or "").strip()) for c in _kids(el)), 0)
        if t == "integer-sum":
            terms, const = [], 0
            for c in _kids(el):
                e = self.expr(c)
                terms += list(e[0])
                const += e[1]
            return (tuple(terms), const)
        self.fail(el, "an integer expression (integer-constant, tokens-count, integer-sum)")

    def path(self, el, q):
        p = self.one(el)
        t = _local(p.tag)
        if t == "globally":
            return (q + "G", self.state(self.one(p)))
        if t == "finally":
            return (q + "F", self.state(self.one(p)))
        if t == "next":
            return (q + "X", None, self.state(self.one(p)))
        if t == "until":
            before = [c for c in _kids(p) if _local(c.tag) == "before"]
            reach = [c for c in _kids(p) if _local(c.tag) == "reach"]
            if len(before) != 1 or len(reach) != 1:
                self.fail(p, "<before> and <reach>")
            return (q + "U", self.state(self.one(before[0])), self.state(self.one(reach[0])))
        self.fail(p, "globally, finally, next or until")


def loads_properties(text: str, file=None) -> list[MccProperty]:
    """Parse a contest ``property-set`` document (at least one property)."""
    from .ctlparse import CTLSyntaxError, check_depth

    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        raise NetFileError(file, f"line {exc.position[0]}", "well-formed XML",
                           L.excerpt(str(exc), 80)) from None
    rd = _Reader(file)
    out = []
    for prop in root.iter():
        if _local(prop.tag) != "property":
            continue
        pid = next((c.text.strip() for c in prop if _local(c.tag) == "id" and c.text), None)
        form = next((c for c in prop if _local(c.tag) == "formula"), None)
        if pid is None or form is None:
            raise NetFileError(file, "element <property>", "an <id> and a <formula>", "one missing")
        L.check_name(pid, file, "element <property>", "a property id")
        f = rd.one(form)
        if _local(f.tag) == "place-bound":
            out.append(MccProperty(pid, "bound", tuple((c.text or "").strip() for c in _kids(f))))
        else:
            formula = rd.state(f)
            try:
                check_depth(formula)
            except CTLSyntaxError as exc:
                raise NetFileError(file, f"property {L.excerpt(pid)}",
                                   f"a formula nested at most {L.MAX_FORMULA_DEPTH} deep",
                                   "deeper nesting (count each operand of a conjunction)") from exc
            out.append(MccProperty(pid, "bool", formula))
    if not out:
        raise NetFileError(file, "root element", "a property set with at least one <property>", "none")
    return out


def load_properties(path) -> list[MccProperty]:
    p = Path(path)
    data = L.read_bounded(p, "a property file")
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise NetFileError(str(p), f"byte {exc.start}", "UTF-8 XML", "bytes that are not UTF-8") from None
    return loads_properties(text, str(p))


def _check_names(net, prop, file):
    from .ctl import names_in

    if prop.kind == "bound":
        places, trans = set(prop.formula), set()
    else:
        places, trans = names_in(prop.formula)
    for n in places:
        if n not in net.place_index:
            raise NetFileError(file, f"property {prop.id}", "place ids of the model", f"{n!r}")
    for n in trans:
        if n not in net.transition_index:
            raise NetFileError(file, f"property {prop.id}", "transition ids of the model", f"{n!r}")


def answer(g, props, file=None) -> list[str]:
    """``FORMULA …`` lines for ``props`` on the reachability graph ``g``."""
    import numpy as np

    from ._ctl_array import _Ctx

    ctx = _Ctx(g)
    lines = []
    for p in props:
        _check_names(g.net, p, file)
        if p.kind == "bound":
            tot = np.zeros(g.num_states, dtype=np.int64)
            for name in p.formula:
                tot += g.tokens(name)
            lines.append(f"FORMULA {p.id} {int(tot.max(initial=0))} {TECHNIQUES}")
        else:
            v = bool(ctx.sat(p.formula)[0])
            lines.append(f"FORMULA {p.id} {'TRUE' if v else 'FALSE'} {TECHNIQUES}")
    return lines


def state_space_lines(g) -> list[str]:
    """The StateSpace examination's four answers."""
    return [
        f"STATE_SPACE STATES {g.num_states} {TECHNIQUES}",
        f"STATE_SPACE TRANSITIONS {g.num_edges} {TECHNIQUES}",
        f"STATE_SPACE MAX_TOKEN_IN_PLACE {max(g.place_bounds().values(), default=0)} {TECHNIQUES}",
        f"STATE_SPACE MAX_TOKEN_PER_MARKING {g.max_tokens_per_marking()} {TECHNIQUES}",
    ]
