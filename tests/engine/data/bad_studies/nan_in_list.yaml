# expect: 8:23
# message: flow.u_inf must be finite, got '.nan' | in case #1 | expected a finite number >= 0
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: [5.0, .nan]
