# A short aeroelastic free-wake case on linear springs: its histories from main at 3a66768
# (before structural nonlinearities existed) are in linear_springs_main.csv.
section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}
flow: {u_inf: 20.0}
motion:
  type: aeroelastic
  initial: {alpha_deg: 5.0, Hz_dot: 0.1}
solver: {dt: 2.0e-3, t_end: 0.2, wake: free, kernel: direct, threads: 1}
output: {wake_every: 0}
