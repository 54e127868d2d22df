# expect: 7:1
# message: unknown key 'sweeep' in the study file (did you mean 'sweep'?) | expected one of the keys study, base, sweep
study: {name: s}
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweeep:
  grid: {flow.u_inf: [5.0]}
