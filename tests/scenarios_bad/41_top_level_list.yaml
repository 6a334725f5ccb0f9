# expect: {file}:2:1: expected a mapping of scenario keys, got a list of 2
- name: bad
- task: {}
