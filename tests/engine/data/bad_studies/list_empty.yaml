# expect: 7:3
# message: list is empty | expected a list of maps of dotted case keys to values, e.g. [{flow.u_inf: 10.0, section.mu: 0.05}]
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  list: []
