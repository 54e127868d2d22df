# expect: 4:18
# message: output.history_every must be an integer, got '2.5' | expected an integer >= 1
output:
  history_every: 2.5
