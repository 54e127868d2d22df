# expect: 9:23
# message: flow.u_inf must be >= 0, got -5.0 | in case #1 | expected a finite number >= 0
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    section.mu: [0.05]
    flow.u_inf: [5.0, -5.0]
