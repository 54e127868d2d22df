# expect: 4:23
# message: unknown key 'flow.u_infinity' | in case #0 | expected one of the keys of 'flow': u_inf, beta_deg, rho
base:
  flow: {u_inf: 10.0, u_infinity: 1.0}
sweep:
  grid: {section.mu: [0.05]}
