# expect: line 6 | expected a declared place in the initial marking | found unknown place 'z'
format: robobk-net/1
name: init
places:
  - name: a
initial: {z: 1}
