# expect: 7:31
# message: invalid YAML: illegal flow end | expected well-formed YAML
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid: {flow.u_inf: [5.0, 6.0}
