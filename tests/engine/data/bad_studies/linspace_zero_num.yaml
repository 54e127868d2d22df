# expect: 8:40
# message: linspace of 'flow.u_inf': num must be >= 1, got 0 | expected an integer >= 1
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: [5.0, 10.0, 0]}
