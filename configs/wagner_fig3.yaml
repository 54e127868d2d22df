# Paper Fig. 3: indicial lift of a sudden start at alpha = 1 deg with a flat wake, compared
# with Wagner's function (validation: tests/validation/test_aerodynamics.cpp).
section: {chord: 1.0}
flow: {u_inf: 20.0, beta_deg: 0.0, rho: 1.225}
motion:
  type: prescribed
  initial: {alpha_deg: 1.0}
solver: {dt: 1.0e-3, t_end: 0.5, wake: flat, vortex_core: 0.0}
output: {history_every: 1, wake_every: 100}
