# expect: 9:1
# message: a second YAML document ('---') in the study file | expected one study per file
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid: {flow.u_inf: [5.0]}
---
base: {}
