# Bifurcation map of the seed section (sigma 0.1, mu 0.05, f_z 2.5 Hz, f_alpha 5 Hz; plunge and
# pitch free, lag locked) on a hardening cubic pitch spring (beta = 40, about alpha_e = 0)
# across the linear flutter speed U_F = 23.6385 m/s (static divergence U_D = 24.8365 m/s),
# free and flat wake side by side (docs/study-file.md, "Bifurcation maps"). Each branch
# continues its state from speed to speed (each case restarts from the checkpoint of the one
# before); a step settles when the amplitude of alpha changes by less than 0.5 % over 10
# cycles (at most 40 s). The up branch starts from a 3 deg perturbation at 20 m/s, where it
# decays; past U_D the state at rest runs away to a static equilibrium of the hardening spring
# (+-sqrt(((U/U_D)^2 - 1)/beta)), not to the limit cycle. The down branch starts from the
# perturbation at 30 m/s and reaches the limit cycle, which it follows down to U_F (a
# supercritical spring: no cycle below it). Group bifurcation of study.h5 has the describing
# function's amplitude beside (linear_lco_amplitude_deg).
# Expected (oracle, flat wake): 2.768 deg at 3.702 Hz at 24.584 m/s, 4.448 deg at 3.826 Hz at
# 26.002 m/s. The wake beyond 3 chords is held to 160 vortices (solver.far_wake, docs/numerics.md,
# "A vortex budget"): a branch runs hundreds of seconds. Long: not in the default run or CI.
study: {name: lco_cubic, description: "cubic pitch spring: bifurcation map over the speed, up and down, free and flat wake"}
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
  solver: {dt: 2.0e-3, t_end: 8.0, kernel: auto, far_wake: {distance: 3.0, max_vortices: 160}}  # t_end: set by the map
  output: {history_every: 1, wake_every: 0}
sweep:
  grid:
    solver.wake: [free, flat]
bifurcation:
  parameter: flow.u_inf
  values: {linspace: [20.0, 30.0, 11]}
  direction: up_down
  settle: {cycles: 10, tolerance: 0.005, max_time: 40.0}
  perturbation: {alpha_deg: 3.0}
