# expect: 11:5
# message: 'flow.u_inf' is swept twice (first at 8:5) | expected each key in one place of the sweep
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: [5.0, 6.0]
  zip:
    section.mu: [0.05, 0.1]
    flow.u_inf: [7.0, 8.0]
