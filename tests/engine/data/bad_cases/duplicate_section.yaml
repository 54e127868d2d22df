# expect: 7:1
# message: duplicate key 'solver' (first given at 3:1)
solver:
  dt: 1.0e-3
flow:
  rho: 1.0
solver:
  t_end: 2.0
