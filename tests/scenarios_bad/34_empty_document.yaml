# expect: {file}:1:1: expected a mapping of scenario keys, got an empty document
# nothing but comments
