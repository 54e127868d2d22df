# expect: 3:1
# message: the case must be a map, got a list
- section
- flow
