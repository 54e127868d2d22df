# expect: 3:15
# message: study.name 'a/b' is empty or has a '/', '\' or newline | expected a non-empty one-line name
study: {name: a/b}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid: {flow.u_inf: [5.0]}
