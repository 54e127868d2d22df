# expect: 6:1
# message: duplicate key 'base' in the study file (first given at 3:1) | expected each key at most once in a map
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
base: {}
sweep:
  grid: {flow.u_inf: [5.0]}
