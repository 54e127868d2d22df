# expect: 8:29
# message: linspace of 'flow.u_inf': start must be a number, got the quoted string '5.0' | expected a finite number (unquoted)
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: ["5.0", 10.0, 3]}
