# Paper Figs. 7a, 8 (wake at t = 3 s): response to an impulse given as an initial velocity,
# from the steady state of Fig. 5 (u = 10 m/s, alpha_e = 5 deg: Hz 0.0167 m, alpha 5.96 deg).
# The steady bound circulation -pi l u sin(alpha) starts the run (no starting vortex).
section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,
          equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}}
flow: {u_inf: 10.0, rho: 1.225}
motion:
  type: aeroelastic
  free: [x, z, alpha]
  initial: {Hx: 0.0, Hz: 0.0167, alpha_deg: 5.96, Hx_dot: 2.0, Hz_dot: 0.0, Gamma_b: -3.2620}
solver: {dt: 1.0e-3, t_end: 3.0, wake: free}
output: {history_every: 1, wake_every: 100}
