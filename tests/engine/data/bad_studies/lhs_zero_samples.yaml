# expect: 8:14
# message: lhs samples must be >= 1, got 0 | expected an integer >= 1
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  lhs:
    samples: 0
    bounds: {flow.u_inf: [5.0, 10.0]}
