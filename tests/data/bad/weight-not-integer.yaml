# expect: line 9 | as an integer | found string 'two'
format: robobk-net/1
name: types
places:
  - name: a
  - name: b
transitions:
  - name: t
    inputs: {a: two}
    outputs: [b]
initial: {a: 1}
