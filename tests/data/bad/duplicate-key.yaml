# expect: line 4 | expected each key once per mapping | found key 'name' repeated
format: robobk-net/1
name: one
name: two
places:
  - name: a
