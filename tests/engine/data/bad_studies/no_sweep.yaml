# expect: 3:1
# message: the study has no sweep | expected a 'sweep:' map with at least one of grid, zip, list, lhs
study: {name: s}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
