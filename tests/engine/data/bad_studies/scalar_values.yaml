# expect: 8:17
# message: the values of 'flow.u_inf' must be a list or a generator, got '5.0' | expected a list of values or a generator such as {linspace: [start, stop, num]}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: 5.0
