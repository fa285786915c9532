# expect: line 4 | expected at least one place | found an empty list
format: robobk-net/1
name: nothing
places: []
transitions: []
