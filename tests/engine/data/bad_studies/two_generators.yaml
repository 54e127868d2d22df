# expect: 8:17
# message: the values of 'flow.u_inf' must be one generator, got 2 | expected one of {linspace: [start, stop, num]}, {logspace: [start_exp, stop_exp, num]}, {geomspace: [start, stop, num]}, {range: [start, stop, step]}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {linspace: [5.0, 10.0, 3], range: [1, 2, 1]}
