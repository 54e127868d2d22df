# expect: 4:17
# message: flow.u_inf must be finite, got '.nan' (in base, where the sweep overrides it) | expected a finite number >= 0
base:
  flow: {u_inf: .nan}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid: {flow.u_inf: [6.0, 8.0]}
