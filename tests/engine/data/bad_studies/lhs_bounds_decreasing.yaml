# expect: 9:26
# message: the bounds of 'flow.u_inf' are not increasing: [10.0, 5.0] | expected low < high
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  lhs:
    samples: 4
    bounds: {flow.u_inf: [10.0, 5.0]}
