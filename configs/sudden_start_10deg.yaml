# Sudden start at alpha = 10 deg, free wake: the normal force tends to rho pi l U^2 sin a cos a
# (steady flat plate without leading-edge suction), Ft stays ~0 (Kutta condition).
section: {chord: 1.0}
flow: {u_inf: 20.0, beta_deg: 0.0, rho: 1.225}
motion:
  type: prescribed
  initial: {alpha_deg: 10.0}
solver: {dt: 2.0e-3, t_end: 2.0, wake: free}
output: {history_every: 1, wake_every: 50}
