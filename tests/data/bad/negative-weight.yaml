# expect: line 10 | positive integer | found -2
format: robobk-net/1
name: wneg
places:
  - name: a
  - name: b
transitions:
  - name: t
    inputs: {a: 1}
    outputs: {b: -2}
initial: {a: 1}
