# Limit cycles of the seed section (sigma 0.1, mu 0.05, f_z 2.5 Hz, f_alpha 5 Hz; plunge and
# pitch free, lag locked) on a hardening cubic pitch spring (beta = 40, about alpha_e = 0)
# past the linear flutter speed U_F = 23.6385 m/s (static divergence U_D = 24.8365 m/s), free
# and flat wake side by side. A plain study over flow.u_inf (issue 12; the bifurcation block
# with continuation from checkpoints is not there yet): every case starts from rest at 3 deg
# with no wake and runs 8 s, which settles the cycle to about 0.3 % (docs/validation.md,
# "Limit cycles"). Each case file holds linear.lco_amplitude_deg / linear.lco_frequency_hz,
# the describing function's prediction, beside the histories (amplitude: half the
# peak-to-peak of alpha over the last second). Below U_F the perturbation decays.
# Expected (oracle, flat wake): 2.768 deg at 3.702 Hz at 24.584 m/s, 4.448 deg at 3.826 Hz at
# 26.002 m/s.
study: {name: lco_cubic, description: "cubic pitch spring: LCO amplitude against the speed, free and flat wake"}
base:
  section:
    sigma: 0.1
    mu: 0.05
    f_x_hz: 12.5
    f_z_hz: 2.5
    f_alpha_hz: 5.0
    equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 0.0}
    nonlinear:
      alpha: {cubic: 40.0}
  flow: {rho: 1.225}
  motion:
    type: aeroelastic
    free: [z, alpha]
    initial: {alpha_deg: 3.0}
  solver: {dt: 2.0e-3, t_end: 8.0, kernel: auto}
  output: {history_every: 1, wake_every: 0}
sweep:
  grid:
    flow.u_inf: [23.0, 24.584, 26.002, 27.184, 28.366]
    solver.wake: [free, flat]
