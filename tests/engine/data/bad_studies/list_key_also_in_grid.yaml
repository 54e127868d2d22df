# expect: 11:8
# message: 'section.mu' is swept twice (first at 8:5) | expected each key in one place of the sweep
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    section.mu: [0.05, 0.1]
  list:
    - {flow.u_inf: 10.0}
    - {section.mu: 0.2}
