# expect: 8:17
# message: 'flow.u_inf' has no values | expected a list of values or a generator such as {linspace: [start, stop, num]}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: []
