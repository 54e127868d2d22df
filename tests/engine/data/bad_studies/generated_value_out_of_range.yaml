# expect: 8:17
# message: flow.u_inf must be >= 0, got -10.0 | in case #0 | value 0 of linspace at 8:17 | expected a finite number >= 0
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: [-10.0, 10.0, 3]}
