# expect: expected a YAML mapping | found an empty document
