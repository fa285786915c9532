# expect: line 4 | expected valid YAML
format: robobk-net/1
places: [a, b
  - name: {c
