# Coarse flutter map (README run command): the paper's section (sigma 0.1, mu 0.05,
# f_alpha 5 Hz) about alpha_e = 0 for five plunge frequencies, i.e. frequency ratios
# f_z / f_alpha = 0.3-0.7. For each, `wakesweep run` searches the speed at which a 0.5 deg
# pitch perturbation stops decaying (nonlinear free wake) and sets it beside p-k theory in
# DIR/study.h5 (group flutter) and DIR/flutter.csv. At f_z = 1.5 Hz flutter (24.97 m/s) and
# static divergence (24.84 m/s) nearly coincide. Coarse: 2 % tolerance, u dt / l about 0.05,
# 3 s records, the far wake beyond 5 chords amalgamated (solver.far_wake: onsets within 0.03 %
# of the full wake's, docs/numerics.md); 30 evaluations, under a minute on 2 cores.
# The fine single-point result is configs/flutter_paper_section.yaml.
study: {name: flutter_map, description: "flutter boundary against the frequency ratio"}
base:
  section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}
  flow: {rho: 1.225}
  motion:
    type: aeroelastic
    free: [x, z, alpha]
    initial: {alpha_deg: 0.5}
  solver: {dt: 2.0e-3, t_end: 3.0, wake: free, kernel: auto, far_wake: {distance: 5.0}}
  output: {history_every: 1, wake_every: 0}
sweep:
  grid: {section.f_z_hz: [1.5, 2.0, 2.5, 3.0, 3.5]}
flutter:
  speed: {min: 19.0, max: 28.0}
  tolerance: 0.02
  scan: 2
