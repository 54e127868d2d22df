# expect: 10:5
# message: duplicate key 'flow.u_inf' in grid (first given at 8:5) | expected each key at most once in a map
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: [5.0]
    section.mu: [0.1]
    flow.u_inf: [6.0]
