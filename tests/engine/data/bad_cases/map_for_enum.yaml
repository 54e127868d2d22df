# expect: 4:11
# message: solver.kernel must be a name, got a map
solver:
  kernel: {name: direct}
