# expect: line 2 | expected format 'robobk-net/1' | found string 'petri/9'
format: petri/9
name: old
places:
  - name: a
