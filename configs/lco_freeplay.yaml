# Bifurcation map of the seed section's freeplay limit cycles below the linear flutter speed
# (U_F = 23.6385 m/s): pitch freeplay of half-width 0.5 and 1.0 deg (offset 0, about
# alpha_e = 0), plunge and pitch free, lag locked, free and flat wake (docs/study-file.md,
# "Bifurcation maps"). Each branch continues its state from speed to speed; a step settles
# when the amplitude of alpha changes by less than 0.5 % over 10 cycles (at most 40 s). Both
# branches start from a 3 deg perturbation (6 and 3 gap half-widths: inside the cycle's basin
# at 0.7 U_F; from 2.8 gap half-widths the section settles on the spring instead, at
# +-delta / (1 - (U/U_D)^2)). The amplitude is proportional to delta for linear aerodynamics;
# the describing function's prediction is beside it (linear_lco_amplitude_deg).
# Expected at 0.7 U_F = 16.547 m/s (oracle, flat wake): A = 2.842 delta at 3.0018 Hz.
# The wake beyond 3 chords is held to 160 vortices (solver.far_wake, docs/numerics.md, "A vortex
# budget"): a branch runs hundreds of seconds. Long: not in the default run or CI.
study: {name: lco_freeplay, description: "pitch freeplay: bifurcation map over the speed, for two gaps, free and flat wake"}
base:
  section:
    sigma: 0.1
    mu: 0.05
    f_x_hz: 12.5
    f_z_hz: 2.5
    f_alpha_hz: 5.0
    equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 0.0}
    nonlinear:
      alpha: {freeplay_deg: 0.5}
  flow: {rho: 1.225}
  motion:
    type: aeroelastic
    free: [z, alpha]
  solver: {dt: 3.0e-3, t_end: 8.0, kernel: auto, far_wake: {distance: 3.0, max_vortices: 160}}  # t_end: set by the map
  output: {history_every: 1, wake_every: 0}
sweep:
  grid:
    section.nonlinear.alpha.freeplay_deg: [0.5, 1.0]
    solver.wake: [free, flat]
bifurcation:
  parameter: flow.u_inf
  values: [14.184, 16.547, 18.911, 21.275]
  direction: up_down
  settle: {cycles: 10, tolerance: 0.005, max_time: 40.0}
  perturbation: {alpha_deg: 3.0}
