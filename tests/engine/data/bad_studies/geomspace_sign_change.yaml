# expect: 8:32
# message: geomspace of 'flow.beta_deg': the ends must be non-zero and of the same sign | expected arguments [start, stop, num] giving at least one value
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.beta_deg: {geomspace: [-1.0, 1.0, 3]}
