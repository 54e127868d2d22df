# Paper Fig. 4a: aeroelastostatic response without pitch (alpha locked at 5 deg), u = 20 m/s,
# released from elastic equilibrium with zero circulation.
section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,
          equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}}
flow: {u_inf: 20.0, rho: 1.225}
motion:
  type: aeroelastic
  free: [x, z]
  initial: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}
solver: {dt: 1.0e-3, t_end: 3.0, wake: free}
output: {history_every: 1, wake_every: 500}
