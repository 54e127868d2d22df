# expect: 5:7
# message: solver.dt must be finite, got '.nan'
solver:
  t_end: 1.0
  dt: .nan
