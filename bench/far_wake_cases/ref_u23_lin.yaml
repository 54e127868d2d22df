section:
  chord: 1.0
  sigma: 0.1
  mu: 0.05
  f_x_hz: 12.5
  f_z_hz: 2.5
  f_alpha_hz: 5.0
  equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 0.0}

flow: {rho: 1.225, u_inf: 23.0}
motion:
  type: aeroelastic
  free: [x, z, alpha]
  initial: {alpha_deg: 0.5}
solver: {dt: 2.0e-3, t_end: 20.0, kernel: fmm, far_wake: {distance: 0.0}}
output: {history_every: 1, wake_every: 0}
