# expect: 4:12
# message: solver.threads must be >= 0, got -2
solver:
  threads: -2
