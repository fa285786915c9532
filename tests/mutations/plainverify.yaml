# Mutations of robobk verify's plain path (petri/plaingraph.py, petri/_ctl_plain.py), which
# gives the verdicts of every net up to 20,000 states and of the bundle check before motion:
# each killed by the comparison with the compiled graph and the array evaluator
# (tests/petri/test_plaingraph.py) or by the feeding net's own report.
mutations:
  - id: plain-eg-deadlock-not-a-maximal-path
    mechanism: EG φ no longer holds in a deadlock where φ holds (a deadlock ends no maximal path)
    file: petri/_ctl_plain.py
    find: 'if z[s] and cnt[s] == 0 and off[s + 1] > off[s]:'
    replace: 'if z[s] and cnt[s] == 0:'
    kills:
      - tests/petri/test_plaingraph.py::test_plain_graph_equals_the_compiled_one[Philosophers-PT-000005]

  - id: plain-until-ignores-the-action-restriction
    mechanism: 'E[φ U[!a] ψ] may step on a-labelled transitions (P7, nothing reaches X5 before a new u1)'
    file: petri/_ctl_plain.py
    find: 'if not z[p] and a[p] and (ok is None or ok[k]):'
    replace: 'if not z[p] and a[p]:'
    kills:
      - tests/petri/test_plaingraph.py::test_verify_reports_are_the_same_on_both_engines

  - id: plain-ax-label-inverted
    mechanism: 'AX[a] φ looks at the steps not labelled a (P2, firing u8 reaches X8)'
    file: petri/_ctl_plain.py
    find: 'return [(t in ids) != neg for t in self.g.trans]'
    replace: 'return [(t in ids) == neg for t in self.g.trans]'
    kills:
      - tests/petri/test_plaingraph.py::test_plain_graph_equals_the_compiled_one[feeding.net.yaml]

  - id: plain-graph-drops-deadlocks
    mechanism: a reachable state with no enabled transition is not reported as a deadlock
    file: petri/plaingraph.py
    find: |
      deads.append(i)
    replace: |
      pass
    kills:
      - tests/petri/test_plaingraph.py::test_plain_graph_equals_the_compiled_one[Philosophers-PT-000005]

  - id: plain-scc-low-link-not-propagated
    mechanism: Tarjan's low link is not passed up the call stack, so components split and liveness, reversibility and home states are misread
    file: petri/plaingraph.py
    find: |
      if low[v] < low[u]:
                              low[u] = low[v]
    replace: |
      pass
    kills:
      - tests/petri/test_plaingraph.py::test_plain_graph_equals_the_compiled_one[feeding.net.yaml]

  - id: structural-invariant-check-inverted
    mechanism: a property's declared invariant (P1, X0+...+X10) is accepted only when some transition breaks it
    file: verification/netcheck.py
    find: |
      if sum(w for p, w in arcs if net.place_index[p] in inside):
    replace: |
      if not sum(w for p, w in arcs if net.place_index[p] in inside):
    kills:
      - tests/robobk/test_cli_startup.py::test_small_verify_loads_no_heavy_library
