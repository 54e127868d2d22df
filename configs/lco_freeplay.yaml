# Freeplay limit cycles of the seed section below the linear flutter speed (U_F = 23.6385
# m/s): pitch freeplay of half-width 0.5 and 1.0 deg (offset 0, about alpha_e = 0), plunge and
# pitch free, lag locked, free and flat wake. A plain study over flow.u_inf (issue 12): each
# case starts from rest at 3 deg pitch (6 and 3 gap half-widths: inside the cycle's basin at
# 0.7 U_F; from 2.8 gap half-widths the section settles on the spring instead, at
# +-delta / (1 - (U/U_D)^2)). The amplitude is proportional to delta for linear aerodynamics;
# the describing function's prediction is in each case file (linear.lco_amplitude_deg).
# Expected at 0.7 U_F = 16.547 m/s (oracle, flat wake): A = 2.842 delta at 3.0018 Hz.
study: {name: lco_freeplay, description: "pitch freeplay: LCO amplitude against the speed and the gap"}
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
    initial: {alpha_deg: 3.0}
  solver: {dt: 3.0e-3, t_end: 8.0, kernel: auto}
  output: {history_every: 1, wake_every: 0}
sweep:
  grid:
    flow.u_inf: [14.184, 16.547, 18.911, 21.275]
    section.nonlinear.alpha.freeplay_deg: [0.5, 1.0]
    solver.wake: [free, flat]
