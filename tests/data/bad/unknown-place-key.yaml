# expect: line 6 | expected a place with keys among | found unknown key 'capcity'
format: robobk-net/1
name: typo
places:
  - name: a
    capcity: 2
initial: {a: 1}
