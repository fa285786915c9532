# expect: line 9 | positive integer | found 0
format: robobk-net/1
name: w0
places:
  - name: a
  - name: b
transitions:
  - name: t
    inputs: {a: 0}
    outputs: {b: 1}
initial: {a: 1}
