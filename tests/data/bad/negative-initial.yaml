# expect: line 7 | expected the initial tokens of 'a' as a non-negative integer | found -1
format: robobk-net/1
name: neg
places:
  - name: a
transitions: []
initial: {a: -1}
