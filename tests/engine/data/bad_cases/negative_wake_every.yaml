# expect: 4:15
# message: output.wake_every must be >= 0, got -1
output:
  wake_every: -1
