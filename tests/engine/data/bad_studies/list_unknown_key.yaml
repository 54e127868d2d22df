# expect: 9:23
# message: unknown case key 'section.muu' (did you mean 'section.mu'?) | expected a dotted key of the case schema (docs/study-file.md)
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  list:
    - {flow.u_inf: 10.0}
    - {flow.rho: 1.2, section.muu: 0.1}
