# expect: 4:7
# message: solver.dt must be <= solver.t_end, got dt = 0.5 > t_end = 0.1
solver:
  dt: 0.5
  t_end: 0.1
