# expect: line 10 | expected a declared place in the outputs of 'go' | found unknown place 'b2'
format: robobk-net/1
name: typo
places:
  - name: a
  - name: b
transitions:
  - name: go
    inputs: [a]
    outputs: [b2]
initial: {a: 1}
