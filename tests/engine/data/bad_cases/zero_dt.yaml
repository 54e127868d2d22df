# expect: 4:7
# message: solver.dt must be > 0, got 0
solver:
  dt: 0
