# expect: line 8 | expected at most 1 token(s) in 'a' (its capacity) | found 3 tokens
format: robobk-net/1
name: cap
places:
  - name: a
    capacity: 1
transitions: []
initial: {a: 3}
