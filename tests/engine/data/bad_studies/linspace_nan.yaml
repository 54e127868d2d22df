# expect: 8:29
# message: linspace of 'flow.u_inf': start must be finite, got '.nan' | expected a finite number
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: [.nan, 10.0, 3]}
