# The MPI tests' study: 12 short aeroelastic cases of the paper's section (two of them beyond
# divergence, so a diverged case travels through the farm too).
study: {name: mpi_check, seed: 5}
base:
  section: {sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0}
  flow: {u_inf: 10.0}
  motion:
    type: aeroelastic
    initial: {alpha_deg: 5.0}
  solver:
    dt: 4.0e-3
    t_end: 0.2
    divergence: {max_alpha_deg: 8.0}
  output: {wake_every: 10}
sweep:
  grid:
    flow.u_inf: [6.0, 12.0, 18.0, 40.0]
  zip:
    section.mu: [0.05, 0.08, 0.1]
    motion.initial.alpha_deg: [5.0, 3.0, 2.0]
