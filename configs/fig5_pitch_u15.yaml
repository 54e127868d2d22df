# Paper Fig. 5: aeroelastostatic response with pitch, alpha0 = alpha_e = 5 deg, u = 15 m/s.
# Steady state (u = 10): alpha 5.96 deg, Hz 0.0167 m, Hx ~ 0 (docs/validation.md).
section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,
          equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}}
flow: {u_inf: 15.0, rho: 1.225}
motion:
  type: aeroelastic
  free: [x, z, alpha]
  initial: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}
solver: {dt: 1.0e-3, t_end: 3.0, wake: free}
output: {history_every: 1, wake_every: 500}
