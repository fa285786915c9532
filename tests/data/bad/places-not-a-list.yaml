# expect: line 4 | expected a list of places | found string 'a b c'
format: robobk-net/1
name: types
places: a b c
