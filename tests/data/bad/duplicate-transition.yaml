# expect: line 10 | expected unique transition names | found transition 't' declared twice
format: robobk-net/1
name: dup
places:
  - name: a
transitions:
  - name: t
    inputs: [a]
    outputs: [a]
  - name: t
    inputs: [a]
initial: {a: 1}
