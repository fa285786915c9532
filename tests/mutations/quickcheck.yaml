# Mutations of robobk check's plain search (petri/quick.py), the one that answers every net up
# to its threshold: each killed by the plain search's comparison with the explicit search
# (pure Python both, so the kill takes seconds; tests/test_mutations.py runs them).
mutations:
  - id: plain-search-inhibitor-off-by-one
    mechanism: an inhibitor arc of weight k blocks its transition only above k tokens, not at k
    file: petri/quick.py
    find: '(kind == "inh" and x >= k)'
    replace: '(kind == "inh" and x > k)'
    kills:
      - tests/petri/test_quick.py::test_plain_agrees_with_the_explicit_search

  - id: plain-search-capacity-one-over
    mechanism: a place may hold one token more than its capacity
    file: petri/quick.py
    find: '(kind == "cap" and x > k)'
    replace: '(kind == "cap" and x > k + 1)'
    kills:
      - tests/petri/test_quick.py::test_plain_agrees_with_the_explicit_search

  - id: plain-search-drops-deadlocks
    mechanism: a state with no enabled transition is not reported as a deadlock
    file: petri/quick.py
    find: |
      deads.append(i)
    replace: |
      pass
    kills:
      - tests/petri/test_quick.py::test_plain_agrees_with_the_explicit_search
      - tests/petri/test_quick.py::test_plain_search_equals_the_compiled_one[Philosophers-PT-000005]

  - id: yaml-reader-substitute-pattern-misses-del
    mechanism: PyYAML's reader, given the small equivalent of its pattern, lets the DEL character through
    file: petri/yamlio.py
    find: '\x7F-\x84'
    replace: '\x80-\x84'
    kills:
      - tests/petri/test_yamlio_fast.py::test_substitute_pattern_finds_the_same_characters_as_pyyamls
