# expect: 8:25
# message: range of 'flow.u_inf': the step must not be zero | expected arguments [start, stop, step] giving at least one value
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: {range: [5.0, 10.0, 0.0]}
