# expect: line 8 | expected each place once in the inputs of 't' | found place 'a' repeated
format: robobk-net/1
name: rep
places:
  - name: a
transitions:
  - name: t
    inputs: [a, a]
initial: {a: 1}
