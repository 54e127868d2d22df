# Paper Fig. 6a: wake at t = 2 s for alpha0 = 10 deg, u = 10 m/s, without pitch.
section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,
          equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 10.0}}
flow: {u_inf: 10.0, rho: 1.225}
motion:
  type: aeroelastic
  free: [x, z]
  initial: {alpha_deg: 10.0}
solver: {dt: 1.0e-3, t_end: 2.0, wake: free}
output: {history_every: 1, wake_every: 1000}
