"""CTL: parser, every operator against a brute-force path semantics, witnesses and lassos."""

from __future__ import annotations

import itertools

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from petri import Net, Place, Transition, fire_sequence
from petri.ctl import CTLSyntaxError, check, nnf, parse, sat, to_text
from petri.examples import mutex_net, philosophers
from petri.fast import reachability_graph


def test_parse_and_print_round_trip():
    for text in ["AG (X0 + X1 == 1)", "EX[u8] X8", "A[!X5 U X3]", "E[true U[!u1] X5]",
                 "AG (X1 -> !E[!X3 U X5])", "enabled(a, b) | deadlock", "2*p >= 3 + q"]:
        f = parse(text)
        assert parse(to_text(f)) == f


@pytest.mark.parametrize("text, col", [("AG (", 5), ("EX[] p", 4), ("p q", 3), ("E[p U", 6),
                                        ("p $ q", 3)])
def test_syntax_errors_name_the_column(text, col):
    with pytest.raises(CTLSyntaxError) as exc:
        parse(text)
    assert exc.value.column == col


def test_unknown_names_are_rejected():
    net = mutex_net()
    with pytest.raises(CTLSyntaxError, match="unknown place 'crit3'"):
        parse("AG !crit3", net)
    with pytest.raises(CTLSyntaxError, match="unknown transition or signal 'jump'"):
        parse("EX[jump] crit1", net)


# ---------------------------------------------------------------- brute force
def _paths(g, s, depth):
    """Every maximal path prefix of ``depth`` steps (shorter if it deadlocks)."""
    out = []

    def go(path):
        succ = g.successors(path[-1][1])
        if len(path) > depth or not succ:
            out.append(path)
            return
        for t, d in succ:
            go(path + [(t, d)])

    go([(None, s)])
    return out


def _brute(g, f, s, depth):
    """Path semantics up to ``depth`` steps: exact on graphs whose every cycle is shorter."""
    op = f[0]
    if op in ("EX", "AX"):
        succ = [d for t, d in g.successors(s)]
        vals = [_brute(g, f[2], d, depth) for d in succ]
        return any(vals) if op == "EX" else all(vals)
    if op in ("EF", "AF", "EG", "AG", "EU", "AU"):
        res = []
        for p in _paths(g, s, depth):
            states = [d for _, d in p]
            if op[1] == "F":
                res.append(any(_brute(g, f[1], x, depth) for x in states))
            elif op[1] == "G":
                finite = not g.successors(states[-1])
                ok = all(_brute(g, f[1], x, depth) for x in states)
                res.append(ok and (finite or len(states) > depth))
            else:
                ok = False
                for x in states:
                    if _brute(g, f[2], x, depth):
                        ok = True
                        break
                    if not _brute(g, f[1], x, depth):
                        break
                res.append(ok)
        return any(res) if op[0] == "E" else all(res)
    if op == "not":
        return not _brute(g, f[1], s, depth)
    if op in ("and", "or", "imp"):
        a, b = _brute(g, f[1], s, depth), _brute(g, f[2], s, depth)
        return {"and": a and b, "or": a or b, "imp": (not a) or b}[op]
    return bool(sat(g, f)[s])


ATOMS = ["a", "b", "c", "deadlock", "true"]


@st.composite
def formulas(draw, depth=2):
    if depth == 0 or draw(st.integers(0, 3)) == 0:
        return parse(draw(st.sampled_from(ATOMS)))
    op = draw(st.sampled_from(["not", "and", "or", "EX", "AX", "EF", "AF", "EG", "AG", "EU", "AU"]))
    sub = formulas(depth - 1)
    if op == "not":
        return ("not", draw(sub))
    if op in ("and", "or"):
        return (op, draw(sub), draw(sub))
    if op in ("EX", "AX"):
        return (op, None, draw(sub))
    if op in ("EU", "AU"):
        return (op, draw(sub), draw(sub))
    return (op, draw(sub))


def small_net():
    # a, b, c with a choice, a cycle and a deadlock reachable
    return Net("s", [Place("a"), Place("b"), Place("c")],
               [Transition("ab", inputs=["a"], outputs=["b"]),
                Transition("ba", inputs=["b"], outputs=["a"]),
                Transition("ac", inputs=["a"], outputs=["c"])], initial={"a": 1})


@settings(max_examples=200, deadline=None)
@given(formulas())
def test_fixpoints_agree_with_path_semantics(f):
    g = reachability_graph(small_net())
    # cycles have length 2, so paths of 6 steps decide every G and U here
    for s in range(g.num_states):
        assert bool(sat(g, f)[s]) == _brute(g, f, s, 6), to_text(f)
        assert bool(sat(g, nnf(f))[s]) == bool(sat(g, f)[s])


def test_counterexamples_are_shortest_and_replay():
    net = philosophers(3)
    g = reachability_graph(net)
    r = check(g, "AG !deadlock")
    assert not r.holds and r.kind == "counterexample"
    assert len(r.trace) == min(len(g.trace_to(d)) for d in g.deadlocks())
    end = fire_sequence(net, r.trace)[-1]
    assert g.index_of(end) in g.deadlocks()


def test_lasso_for_a_failed_eventually():
    net = small_net()
    g = reachability_graph(net)
    r = check(g, "AF c")
    assert not r.holds and r.loop_start is not None
    assert r.states[-1] == r.states[r.loop_start]
    assert r.trace == ["ab", "ba"]
    w = check(g, "EF c")
    assert w.holds and w.kind == "witness" and w.trace == ["ac"]


def test_action_labels():
    g = reachability_graph(mutex_net())
    assert check(g, "EX[enter1] crit1").holds
    assert not check(g, "EX[enter1] crit2").holds
    assert check(g, "AG (crit1 -> AX[leave1] idle1)").holds
    assert check(g, "!E[true U[!enter2] crit2]").holds      # crit2 only through enter2
    assert check(g, "E[true U[!enter1] crit2]").holds


def test_integer_atoms():
    g = reachability_graph(mutex_net())
    assert check(g, "AG (crit1 + crit2 + lock == 1)").holds
    assert check(g, "AG (2*lock <= 2)").holds
    assert not check(g, "AG (idle1 + idle2 >= 2)").holds
    assert check(g, "EF enabled(leave2)").holds


def test_package_level_functions_take_a_net():
    import petri

    assert petri.check(mutex_net(), "AG !(crit1 & crit2)").holds
    assert bool(petri.sat(mutex_net(), "lock")[0])
    assert petri.p_invariants(mutex_net())
