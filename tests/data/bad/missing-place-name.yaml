# expect: line 5 | expected a place with a 'name' | found no 'name' key
format: robobk-net/1
name: anon
places:
  - description: a place without a name
