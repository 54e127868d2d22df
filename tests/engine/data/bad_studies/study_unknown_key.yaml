# expect: 3:18
# message: unknown key 'sed' in study (did you mean 'seed'?) | expected one of the keys name, seed, description
study: {name: s, sed: 1}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid: {flow.u_inf: [5.0]}
