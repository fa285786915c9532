# expect: line 6 | expected a net with keys among | found unknown key 'transition'
format: robobk-net/1
name: typo
places:
  - name: a
transition:
  - name: t
    inputs: [a]
initial: {a: 1}
