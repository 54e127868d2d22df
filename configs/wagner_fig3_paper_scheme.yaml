# Paper Fig. 3 with the paper's own fixed-position shedding (strengths frozen inside a step,
# delta = 0.1), for comparison with the default scheme (docs/numerics.md).
section: {chord: 1.0}
flow: {u_inf: 20.0, beta_deg: 0.0, rho: 1.225}
motion:
  type: prescribed
  initial: {alpha_deg: 1.0}
solver: {dt: 1.0e-3, t_end: 0.5, wake: flat, shedding: fixed_position, shed_offset: 0.1}
output: {history_every: 1, wake_every: 100}
