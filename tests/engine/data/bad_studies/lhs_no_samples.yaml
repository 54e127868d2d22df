# expect: 7:3
# message: lhs has no 'samples' | expected {samples: N, seed: S, bounds: {KEY: [low, high], ...}}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  lhs:
    bounds: {flow.u_inf: [5.0, 10.0]}
