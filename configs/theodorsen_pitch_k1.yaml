# Harmonic pitch about the midchord, 1 deg at k = omega b / U = 1 (f = 6.366 Hz at 20 m/s):
# compare the loads after the transient with Theodorsen's (docs/validation.md).
section: {chord: 1.0}
flow: {u_inf: 20.0, rho: 1.225}
motion:
  type: prescribed
  initial: {alpha_deg: 0.0}
  pitch: {amplitude_deg: 1.0, frequency_hz: 6.366197723675814, phase_deg: 0.0}
solver: {dt: 1.25e-3, t_end: 0.7854, wake: free}
output: {history_every: 1, wake_every: 100}
