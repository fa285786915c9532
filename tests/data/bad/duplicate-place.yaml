# expect: line 6 | expected unique place names | found place 'a' declared twice
format: robobk-net/1
name: dup
places:
  - name: a
  - name: a
transitions: []
initial: {a: 1}
