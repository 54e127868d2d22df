# expect: 7:3
# message: unknown key 'grids' in sweep (did you mean 'grid'?) | expected one of the keys grid, zip, list, lhs
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grids: {flow.u_inf: [5.0]}
