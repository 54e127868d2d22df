# Harmonic plunge, 0.01 chord at k = 0.5 (f = 3.183 Hz at 20 m/s): Theodorsen's loads.
section: {chord: 1.0}
flow: {u_inf: 20.0, rho: 1.225}
motion:
  type: prescribed
  initial: {alpha_deg: 0.0}
  plunge: {amplitude: 0.01, frequency_hz: 3.183098861837907, phase_deg: 0.0}
solver: {dt: 1.25e-3, t_end: 1.2566, wake: free}
output: {history_every: 1, wake_every: 100}
