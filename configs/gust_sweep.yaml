# Gust envelope of the seed section (paper's section: sigma 0.1, mu 0.05, 2.5/5 Hz plunge/pitch,
# lag locked) at rest at alpha_e = 0, u = 10 m/s: 1-cos gusts of length L/l = 2 ... 100 (eight
# lengths, log-spaced: 2 (50)^(i/7), rounded) at two amplitudes w0/u = 0.01 and 0.1, free wake
# (far wake beyond 5 chords amalgamated). Each case runs until the gust has passed plus 1.5 s
# and stores the linear Duhamel response's peaks as linear.gust_* (docs/model.md, "Gusts").
# `python3 -m wakesweep report DIR` draws plot_gust_envelope (peak load and deflection against
# gust length, free wake beside the linear reference).
study: {name: gust_sweep, seed: 1, description: "1-cos gust envelope of the seed section"}
base:
  section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,
            equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 0.0}}
  flow: {u_inf: 10.0, rho: 1.225}
  motion: {type: aeroelastic, free: [z, alpha]}
  solver: {dt: 2.0e-3, t_end: 2.0, wake: free, kernel: auto, far_wake: {distance: 5.0}}
  gust: {type: one_minus_cosine, amplitude: 0.1, length: 2.0, front: 0.5}
  output: {history_every: 1, wake_every: 0}
sweep:
  grid:
    gust.amplitude: [0.1, 1.0]
  zip:
    gust.length: [2.0, 3.5, 6.0, 10.5, 18.5, 32.5, 57.0, 100.0]
    solver.t_end: [1.7, 1.85, 2.1, 2.55, 3.35, 4.75, 7.2, 11.5]
