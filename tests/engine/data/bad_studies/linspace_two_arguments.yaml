# expect: 8:28
# message: linspace of 'flow.u_inf' takes three arguments, got a list | expected a list [start, stop, num]
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: [5.0, 10.0]}
