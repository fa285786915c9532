# expect: line 7 | expected transition names distinct from place names | found 'a' names both a place and a transition
format: robobk-net/1
name: clash
places:
  - name: a
transitions:
  - name: a
    inputs: [a]
