# expect: 8:18
# message: unknown key 'linspce' in the values of 'flow.u_inf' (did you mean 'linspace'?) | expected one of the keys linspace, logspace, geomspace, range
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspce: [5.0, 10.0, 3]}
