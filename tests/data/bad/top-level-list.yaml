# expect: line 2 | expected a net as a mapping | found a list
- name: a
- name: b
