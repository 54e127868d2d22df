# expect: 6:1
# message: the sweep is empty | expected a map with at least one of grid, zip, list, lhs
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
