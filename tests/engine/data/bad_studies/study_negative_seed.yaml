# expect: 3:24
# message: study.seed must be >= 0, got -1 | expected an integer >= 0
study: {name: s, seed: -1}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid: {flow.u_inf: [5.0]}
