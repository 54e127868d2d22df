# expect: 4:7
# message: solver.dt must be a number, got a list
solver:
  dt: [1.0e-3]
