# A cheap bifurcation map for the plumbing tests (engine: test_bifurcation_study.cpp, pytest:
# postprocess/tests/test_bifurcation.py): the seed section (U_F = 23.64 m/s) on a hardening
# cubic pitch spring (beta = 40, about alpha_e = 0), flat wake, a coarse step, two speeds:
# 0.85 U_F (the perturbation decays) and 1.2 U_F (a limit cycle, 6.5 deg in the oracle of
# tests/validation/test_limit_cycles.cpp), up and down. The physics of the limit cycles is
# validated in tests/validation/test_limit_cycles.cpp and test_hysteresis.cpp.
study: {name: flat_bifurcation}
base:
  section:
    equilibrium: {alpha_deg: 0.0}
    nonlinear: {alpha: {cubic: 40.0}}
  motion: {type: aeroelastic}
  solver: {dt: 4.0e-3, t_end: 1.0, wake: flat, far_wake: {distance: 8.0}}
  output: {wake_every: 0}
bifurcation:
  parameter: flow.u_inf
  values: [20.0, 28.0]
  direction: up_down
  settle: {cycles: 3, tolerance: 0.03, max_time: 12.0, floor_deg: 0.1}
  perturbation: {alpha_deg: 0.5}
