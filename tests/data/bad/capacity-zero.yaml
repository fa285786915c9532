# expect: line 6 | expected the capacity of 'a' as a positive integer | found 0
format: robobk-net/1
name: cap
places:
  - name: a
    capacity: 0
