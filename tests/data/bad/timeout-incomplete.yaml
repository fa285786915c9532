# expect: line 6 | expected a timeout with 'seconds' and 'signal' | found keys seconds
format: robobk-net/1
name: timer
places:
  - name: a
    timeout: {seconds: 5}
