# expect: 4:18
# message: output.history_every must be >= 1, got 0
output:
  history_every: 0
