# expect: 8:5
# message: unknown case key 'flow' (did you mean 'flow.u_inf'?) | expected a dotted key of the case schema (docs/study-file.md)
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow: [5.0, 6.0]
