# Flutter speed of the paper's section (sigma 0.1, mu 0.05, 12.5 / 2.5 / 5 Hz) from
# nonlinear free-wake runs, fine: tolerance 0.2 %, u dt / l about 0.024, 4 s records (the fit
# window is the second half). Linear theory: p-k 23.6385 m/s at 3.619 Hz, divergence
# 24.8365 m/s (`wakesweep linear`). tests/validation/test_flutter_boundary.cpp runs the
# coarse version of this search. Result (docs/validation.md): 23.676 +- 0.019 m/s at
# 3.616 Hz, ratio 1.0016 to p-k; 6 evaluations, about 4.5 minutes on 2 cores.
study: {name: flutter_paper_section}
base:
  section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}
  flow: {rho: 1.225}
  motion:
    type: aeroelastic
    free: [x, z, alpha]
    initial: {alpha_deg: 0.5}
  solver: {dt: 1.0e-3, t_end: 4.0, wake: free}
  output: {history_every: 1, wake_every: 0}
flutter:
  speed: {min: 20.0, max: 27.0}
  tolerance: 0.002
  scan: 3
