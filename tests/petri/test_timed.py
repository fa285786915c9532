"""Time Petri nets: the state-class graph (petri.timed) and bounded response (petri.tctl).

Hand-made nets whose classes are worked out by hand, properties that hold and fail (each
counterexample replayed with concrete clocks), and a cross-check of both against an
exhaustive discrete-time unfolding (tests/petri/discrete_tpn.py) on random integer nets.
"""

from __future__ import annotations

import random
from fractions import Fraction as F

import pytest

from petri.ctlparse import CTLSyntaxError
from petri.errors import StateSpaceLimit
from petri.net import Net, Place, Transition
from petri.tctl import check_response, holds_at, parse_timed
from petri.timed import (TimedReplayError, from_net, replay_timed, state_class_graph,
                         with_requests)
from tests.petri import discrete_tpn


def _net(places, transitions, initial):
    return Net("n", tuple(Place(p) for p in places),
               tuple(Transition(n, None, i, o, h) for n, i, o, h in transitions), initial)


def _domain(tpn, c):
    """{variable: (eft, lft)} of a class (its interval bounds in seconds, lft None for ∞)."""
    return {v: (-tpn.seconds(c.dbm[0][i]), tpn.seconds(c.dbm[i][0]))
            for i, v in enumerate(c.vars, 1)}


def test_concurrent_pair_has_the_four_classes_worked_out_by_hand():
    # t1 [1,2] and t2 [2,3], independent.  C0: θ1 ∈ [1,2], θ2 ∈ [2,3].  t1 first (θ1 ≤ θ2)
    # leaves θ2 − θ1 ∈ [0,2]; t2 first needs θ2 ≤ θ1, so both are 2 and θ1 − θ2 = 0.
    net = _net(["p1", "p2", "p3", "p4"], [("t1", ["p1"], ["p3"], ()), ("t2", ["p2"], ["p4"], ())],
               {"p1": 1, "p2": 1})
    tpn = from_net(net, {"t1": (1, 2), "t2": (2, 3)})
    g = state_class_graph(tpn)
    by_m = {c.marking: c for c in g.classes}
    assert len(g.classes) == 4 and len(g.edges) == 4
    assert _domain(tpn, by_m[(1, 1, 0, 0)]) == {0: (1, 2), 1: (2, 3)}
    assert by_m[(1, 1, 0, 0)].dbm[1][2] == 0          # θ1 − θ2 ≤ 0 (closure)
    half = from_net(net, {"t1": (0.5, 2), "t2": (2, 3)})  # counted in half seconds
    assert half.unit == F(1, 2) and state_class_graph(half).classes[0].dbm[0][1] == -1
    assert _domain(tpn, by_m[(0, 1, 1, 0)]) == {1: (0, 2)}
    assert _domain(tpn, by_m[(1, 0, 0, 1)]) == {0: (0, 0)}
    assert _domain(tpn, by_m[(0, 0, 1, 1)]) == {}


def test_timing_prunes_a_conflict_that_the_untimed_net_resolves_both_ways():
    # t1 [0,1] and t2 [2,3] share p: t1 must fire before t2 may, so t2 never fires.
    net = _net(["p", "a", "b"], [("t1", ["p"], ["a"], ()), ("t2", ["p"], ["b"], ())], {"p": 1})
    g = state_class_graph(from_net(net, {"t1": (0, 1), "t2": (2, 3)}))
    assert g.markings == {(1, 0, 0), (0, 1, 0)}
    assert state_class_graph(from_net(net, {"t1": (0, 2), "t2": (2, 3)})).markings == \
        {(1, 0, 0), (0, 1, 0), (0, 0, 1)}                 # at 2 both may fire


def test_a_persistent_transition_keeps_its_clock_and_a_re_enabled_one_restarts():
    # a [1,1] then c [1,1] loop p3 -> p1 (re-enabling a); b [0,5] on p2 stays enabled.
    net = _net(["p1", "p2", "p3", "q"],
               [("a", ["p1"], ["p3"], ()), ("b", ["p2"], ["q"], ()), ("c", ["p3"], ["p1"], ())],
               {"p1": 1, "p2": 1})
    tpn = from_net(net, {"a": (1, 1), "b": (0, 5), "c": (1, 1)})
    g = state_class_graph(tpn)
    after_a = [c for c in g.classes if c.marking == (0, 1, 1, 0)]
    # b's time left after a at 1, 3 and 5: 5 − 1, 5 − 3, 5 − 5 (a class each)
    assert sorted(_domain(tpn, c)[1] for c in after_a) == [(0, 0), (0, 2), (0, 4)]
    with pytest.raises(TimedReplayError, match="past its lft"):
        replay_timed(tpn, [("a", 1), ("c", 2), ("a", 3), ("c", 4), ("a", 5), ("c", 6)])
    assert replay_timed(tpn, [("a", 1), ("c", 2), ("b", 2), ("a", 3)])[-1] == (0, 0, 1, 1)


def test_replay_refuses_an_early_firing_and_a_disabled_one():
    net = _net(["p", "a"], [("t", ["p"], ["a"], ())], {"p": 1})
    tpn = from_net(net, {"t": (2, 5)})
    with pytest.raises(TimedReplayError, match="before its eft"):
        replay_timed(tpn, [("t", 1)])
    with pytest.raises(TimedReplayError, match="not enabled"):
        replay_timed(tpn, [("t", 2), ("t", 3)])
    with pytest.raises(TimedReplayError, match="past its lft"):
        replay_timed(tpn, [], until=6)


def _prop(tpn, text):
    return parse_timed(text, tpn.places, {t.label for t in tpn.transitions} |
                       {p[:-1] for p in tpn.places if p.endswith("?")})


def _check_counterexample(tpn, prop, r):
    """The counterexample replays, the wait starts where φ ∧ ¬ψ holds, ψ never holds from
    there to the end, and the end lies beyond the bound."""
    ms = replay_timed(tpn, r.steps, until=r.end_time)
    val = [lambda k, n, m=m: m[tpn.place_index[n if k == "place" else n + "?"]] for m in ms]
    assert holds_at(prop.premise, val[r.start])
    assert not any(holds_at(prop.response, v) for v in val[r.start:])
    assert r.end_time - r.start_time > prop.bound


def test_bounded_response_holds_with_its_worst_case_and_fails_with_a_timed_trace():
    net = _net(["p0", "p1", "p2"], [("go", ["p0"], ["p1"], ()), ("done", ["p1"], ["p2"], ())],
               {"p0": 1})
    tpn = from_net(net, {"go": (1, 4), "done": (2, 5)})
    ok = check_response(tpn, _prop(tpn, "AG (p1 -> AF[0,5] p2)"))
    assert ok.holds and ok.worst == 5 and ok.triggered
    assert check_response(tpn, _prop(tpn, "AG (p0 -> AF<=9 p2)")).worst == 9
    bad = check_response(tpn, _prop(tpn, "AG (p0 -> AF[0,8.5] p2)"))
    assert not bad.holds and bad.steps[0][0] == "go"
    assert bad.end_time == 9                               # the longest wait is shown
    _check_counterexample(tpn, _prop(tpn, "AG (p0 -> AF[0,8.5] p2)"), bad)
    never = check_response(from_net(net, {"go": (1, 4)}), _prop(tpn, "AG (p1 -> AF[0,100] p2)"))
    assert not never.holds and never.forever            # done has no lft: time passes for ever


def test_the_class_limit_ends_a_search_with_state_space_limit():
    net = _net(["p", "q"], [("a", ["p"], ["q"], ()), ("b", ["q"], ["p"], ())], {"p": 1})
    tpn = from_net(net, {"a": (1, 2), "b": (0, 3)})
    assert len(state_class_graph(tpn, max_classes=2).classes) == 2
    with pytest.raises(StateSpaceLimit, match="limit of 1 states"):
        state_class_graph(tpn, max_classes=1)
    with pytest.raises(StateSpaceLimit, match="limit of 1 states"):
        check_response(tpn, _prop(tpn, "AG (p -> AF[0,9] q)"), max_classes=1)


def test_a_deadlock_while_waiting_is_a_violation():
    net = _net(["p0", "p1"], [("go", ["p0"], ["p1"], ())], {"p0": 1})
    tpn = from_net(net, {"go": (0, 1)})
    r = check_response(tpn, _prop(tpn, "AG (p1 -> AF[0,1000] p0)"))
    assert not r.holds and r.forever and [s for s, _ in r.steps] == ["go"]


def test_a_preemptive_request_is_handled_within_its_latency():
    # a state machine x -> y -> x with a stop s from each: with the request pre-emptive,
    # "s pending -> AF[0,0.5] z" holds; without pre-emption the token may hop and restart it.
    net = _net(["x", "y", "z"], [("xy", ["x"], ["y"], ()), ("yx", ["y"], ["x"], ()),
                                 ("sx", ["x"], ["z"], ()), ("sy", ["y"], ["z"], ())], {"x": 1})
    base = from_net(net, {"xy": (0, 0.4), "yx": (0, 0.4)})
    base = type(base)(base.name, base.places, tuple(
        t if t.name not in ("sx", "sy") else type(t)(t.name, "s", t.pre, t.post, t.inhibit,
                                                     t.eft, t.lft) for t in base.transitions),
        base.initial)
    pre = with_requests(base, "s", 0.5, preemptive=True)
    r = check_response(pre, _prop(pre, "AG (s -> AF[0,0.5] z)"))
    assert r.holds and r.worst == F(1, 2)
    free = with_requests(base, "s", 0.5, preemptive=False)
    bad = check_response(free, _prop(free, "AG (s -> AF[0,0.5] z)"))
    assert not bad.holds
    _check_counterexample(free, _prop(free, "AG (s -> AF[0,0.5] z)"), bad)


@pytest.mark.parametrize("text, message", [
    ("AG (p0 -> AF[1,5] p1)", "lower bound of 0"),
    ("AG (p0 -> AF[0,x] p1)", "decimal number"),
    ("AG (p9 -> AF[0,5] p1)", "unknown place or signal 'p9'"),
    ("AF[0,5] p1", "of the form AG"),
    ("AG (p0 -> AF[0,5] (p1 &))", "expected a place"),
    ("AG (" + "!" * 3000 + "p0 -> AF[0,5] p1)", "nested at most 100 deep"),
    ("AG (" + "(" * 400 + "p0 -> AF[0,5] p1)", "nested at most 100 deep"),
    ("AG (p0 -> AF[0,5] p1" + " | p1" * 5000 + ")", "at most 10,000 characters"),
    ("AG (p0 -> AF[0,1" + "0" * 30 + "] p1)", "at most 1000000 s"),
])
def test_malformed_timed_formulas_name_what_was_expected(text, message):
    with pytest.raises(CTLSyntaxError, match=message.replace("(", r"\(")):
        parse_timed(text, ["p0", "p1"], [])


def _random_tpn(rng):
    """A random net of 3–4 places and 3–5 transitions that moves two tokens (each transition
    one input, one output: bounded), some inhibitor arcs, integer intervals."""
    places = [f"p{i}" for i in range(rng.randint(3, 4))]
    ts, iv = [], {}
    for k in range(rng.randint(3, 5)):
        a, b = rng.choice(places), rng.choice(places)
        inh = [rng.choice(places)] if rng.random() < 0.25 else []
        inh = [p for p in inh if p != a]
        ts.append((f"t{k}", [a], [b], inh))
        lo = rng.randint(0, 2)
        iv[f"t{k}"] = (lo, None if rng.random() < 0.15 else lo + rng.randint(0, 2))
    init = {places[0]: 1, rng.choice(places): 1}
    init = {p: init.get(p, 0) + (1 if p == places[0] and len(init) == 1 else 0) for p in init}
    return from_net(_net(places, ts, init), iv), places


def test_state_classes_and_worst_waits_agree_with_the_discrete_time_unfolding():
    rng = random.Random(22)
    compared = finite = failing = 0
    for _ in range(80):
        tpn, places = _random_tpn(rng)
        markings, _ = discrete_tpn.explore(tpn)
        assert state_class_graph(tpn).markings == markings
        phi, psi = rng.sample(places, 2)
        cap = 10
        prop = _prop(tpn, f"AG ({phi} -> AF[0,{cap}] {psi})")
        _, worst = discrete_tpn.explore(tpn, prop, cap)
        r = check_response(tpn, prop)
        assert r.holds == (worst is not None)
        if r.holds:
            assert r.worst == worst
            finite += worst > 0
            if worst > 0:                       # one below the worst fails, and replays
                tight = _prop(tpn, f"AG ({phi} -> AF[0,{worst - 1}.5] {psi})")
                t = check_response(tpn, tight)
                assert not t.holds and t.end_time - t.start_time == worst
                _check_counterexample(tpn, tight, t)
                failing += 1
        else:
            _check_counterexample(tpn, prop, r)
        compared += 1
    assert compared == 80 and finite >= 10 and failing >= 10


# TINA 3.7.0's own example nets and the state class graphs TINA computed for them, as shipped
# in its distribution (nets/ifip.net and nets/ifip.aut: the example of Berthomieu & Menasche,
# IFIP 1983, and Berthomieu & Diaz 1991; nets/abp.net and nets/abp.aut: an alternating bit
# protocol).  Nets in TINA's .net syntax; graphs as (source, transition, target).
TINA = {
    "ifip": ("""tr t1 [4,9] p2*2 p1 -> p3 p5 p4
tr t2 [0,2] p4 -> p2
tr t3 [1,3] p5 -> p2
tr t4 [0,2] p3 -> p3
tr t5 [0,3] p3 -> p1
pl p1 (1)
pl p2 (2)""", 12, [
        (0, "t1", 1), (1, "t2", 2), (1, "t3", 3), (1, "t4", 4), (1, "t5", 5), (2, "t3", 6),
        (2, "t4", 7), (2, "t5", 8), (3, "t2", 6), (3, "t4", 9), (3, "t5", 10), (4, "t2", 7),
        (4, "t3", 9), (4, "t4", 4), (4, "t5", 5), (5, "t2", 8), (5, "t3", 10), (6, "t4", 11),
        (6, "t5", 0), (7, "t3", 11), (7, "t4", 7), (7, "t5", 8), (8, "t3", 0), (9, "t2", 11),
        (9, "t4", 9), (9, "t5", 10), (10, "t2", 0), (11, "t4", 11), (11, "t5", 0)]),
    "abp": ("""tr t1 [0,w[ p1  -> p2 p9
tr t2 [5,6] p2  -> p2 p9
tr t3 [0,1] p2 p10 -> p3
tr t4 [0,w[ p3  -> p4 p11
tr t5 [5,6] p4  -> p4 p11
tr t6 [0,1] p4 p12 -> p1
tr t7 [0,1] p5 p9 -> p6
tr t8 [0,2] p6  -> p7 p10
tr t9 [0,1] p7 p9 -> p6
tr t10 [0,1] p7 p11 -> p8
tr t11 [0,2] p8 -> p5 p12
tr t12 [0,1] p5 p11 -> p8
tr t13 [0,1] p9 ->
tr t14 [0,1] p10 ->
tr t15 [0,1] p11 ->
tr t16 [0,1] p12 ->
pl p1 (1)
pl p5 (1)""", 16, [
        (0, "t1", 1), (1, "t13", 2), (1, "t7", 3), (2, "t2", 1), (3, "t8", 4), (4, "t14", 5),
        (4, "t3", 6), (5, "t2", 7), (6, "t4", 8), (7, "t13", 9), (7, "t9", 3), (8, "t10", 10),
        (8, "t15", 11), (9, "t2", 7), (10, "t11", 12), (11, "t5", 8), (12, "t16", 13),
        (12, "t6", 0), (13, "t5", 14), (14, "t12", 10), (14, "t15", 15), (15, "t5", 14)]),
}


def _tina_net(text):
    """A net in the subset of TINA's .net format above (closed or ``[a,w[`` intervals)."""
    def arcs(words):
        out = {}
        for w in words:
            name, _, k = w.partition("*")
            out[name] = out.get(name, 0) + int(k or 1)
        return out

    ts, iv, init, places = [], {}, {}, set()
    for line in text.splitlines():
        w = line.split()
        if w[0] == "tr":
            lo, hi = w[2].strip("[]").split(",")
            arrow = w.index("->")
            ins, outs = arcs(w[3:arrow]), arcs(w[arrow + 1:])
            places |= set(ins) | set(outs)
            ts.append((w[1], ins, outs, ()))
            iv[w[1]] = (int(lo), None if hi.startswith("w") else int(hi))
        else:
            init[w[1]] = int(w[2].strip("()"))
            places.add(w[1])
    order = sorted(places, key=lambda p: int(p[1:]))
    return from_net(_net(order, ts, init), iv)


@pytest.mark.parametrize("name", sorted(TINA))
def test_the_state_class_graph_is_the_one_tina_computes(name):
    """Same number of classes and edges, and the same graph: following the same transitions
    from the initial classes maps TINA's classes one to one onto ours (a state class graph
    has at most one successor per transition, so this is an isomorphism test)."""
    text, n, edges = TINA[name]
    tpn = _tina_net(text)
    g = state_class_graph(tpn)
    assert (len(g.classes), len(g.edges)) == (n, len(edges))
    names = [t.name for t in tpn.transitions]
    ours = {(i, names[k]): j for i, k, j in g.edges}
    theirs = {(i, t): j for i, t, j in edges}
    assert len(ours) == len(g.edges) and len(theirs) == len(edges)    # deterministic
    iso, todo = {0: 0}, [0]
    while todo:
        a = todo.pop()
        out_t = sorted(t for (i, t) in theirs if i == a)
        assert out_t == sorted(t for (i, t) in ours if i == iso[a])
        for t in out_t:
            b, b2 = theirs[(a, t)], ours[(iso[a], t)]
            if b in iso:
                assert iso[b] == b2
            else:
                assert b2 not in iso.values()
                iso[b] = b2
                todo.append(b)
    assert len(iso) == n


def test_a_self_loop_on_a_shared_place_restarts_the_other_transitions_clock():
    # loop [0,1] takes p's token and puts it back: in M − Pre(loop) u is disabled, so u is newly
    # enabled after each loop (the intermediate semantics, TINA's) and may be put off for ever.
    net = _net(["p", "q"], [("loop", ["p"], ["p"], ()), ("u", ["p"], ["q"], ())], {"p": 1})
    tpn = from_net(net, {"loop": (1, 1), "u": (2, 2)})
    r = check_response(tpn, _prop(tpn, "AG (p -> AF[0,3] q)"))
    assert not r.holds and [s for s, _ in r.steps] == ["loop"] * len(r.steps)
    _check_counterexample(tpn, _prop(tpn, "AG (p -> AF[0,3] q)"), r)
    with pytest.raises(TimedReplayError, match="past its lft"):       # without loop: u by 2
        replay_timed(tpn, [], until=F(5, 2))


STATE_TOKENS = ["(", ")", "->", "p0", "p1", "a", "s", "!", "&", "|", "true", "x", " ", "AF[0,1]"]
BOUNDS = ["AF[0,3] ", "AF<=0.5 ", "AF[1,2] ", "AF[0,٣] ", "AF[0," + "9" * 25 + "] ", "AF[0,", "AF<="]


def _state_text(rng, depth):
    """A random state formula, one time in four with a stray token put in."""
    def gen(d):
        if d == 0 or rng.random() < 0.3:
            return rng.choice(["p0", "p1", "a", "true", "!p0"])
        return f"({gen(d - 1)} {rng.choice(['&', '|', '->'])} {gen(d - 1)})"
    text = gen(depth)
    if rng.random() < 0.25:
        i = rng.randrange(len(text) + 1)
        text = text[:i] + rng.choice(STATE_TOKENS) + text[i:]
    return text


def test_random_timed_formulas_parse_and_check_or_are_refused_cleanly():
    """Whatever the text, parse_timed either refuses it with CTLSyntaxError or gives a property
    the checker answers (no other exception)."""
    rng = random.Random(5)
    net = _net(["p0", "p1"], [("a", ["p0"], ["p1"], ()), ("b", ["p1"], ["p0"], ())], {"p0": 1})
    tpn = with_requests(from_net(net, {"a": (0, 2)}), "a", 0.5, preemptive=True)
    answered = 0
    for _ in range(2000):
        phi, psi = (_state_text(rng, 3) for _ in range(2))
        text = rng.choice(["AG (", "AG(", "EF (", ""]) + phi + rng.choice([" -> ", "->", " "]) + \
            rng.choice(BOUNDS) + psi + rng.choice([")", "", "))"])
        try:
            prop = parse_timed(text, tpn.places, {"a", "s"})
        except CTLSyntaxError:
            continue
        if "s" in prop.signals:
            continue                                   # no request place for s in this net
        check_response(tpn, prop)
        answered += 1
    assert answered >= 30
