# expect: 4:16
# message: solver.shed_offset must be > 0, got 0
solver:
  shed_offset: 0
