# The default study (README quickstart): the paper's aeroelastic cases (Figs. 3-9) at a
# coarser step than configs/fig*.yaml, and a coarse speed sweep of the paper's section about
# alpha_e = 0 up to its linear flutter speed (23.64 m/s, `wakesweep linear`), the far wake
# beyond 5 chords amalgamated (solver.far_wake, docs/numerics.md) except in the cases of
# Figs. 4-6, whose wakes are drawn whole. Under a minute on 2 cores; `python3 -m wakesweep
# report DIR` draws the figures.
study: {name: default, seed: 1, description: "paper cases and a coarse speed sweep"}
base:
  section: {chord: 1.0, sigma: 0.1, mu: 0.05, f_x_hz: 12.5, f_z_hz: 2.5, f_alpha_hz: 5.0,
            equilibrium: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}}
  flow: {u_inf: 10.0, rho: 1.225}
  motion:
    type: aeroelastic
    free: [x, z, alpha]
    initial: {Hx: 0.0, Hz: 0.0, alpha_deg: 5.0}
  solver: {dt: 2.0e-3, t_end: 2.0, wake: free, kernel: auto, far_wake: {distance: 5.0}}
  output: {history_every: 1, wake_every: 250}
sweep:
  list:
    # Fig. 3: Wagner, sudden start at 1 deg with a flat wake
    - {motion.type: prescribed, motion.initial.alpha_deg: 1.0, flow.u_inf: 20.0,
       solver.wake: flat, solver.dt: 1.0e-3, solver.t_end: 0.5}
    # Fig. 4: without pitch, alpha0 = 5 deg, u = 10, 20, 30 m/s
    # Figs. 4-6 keep every vortex (far_wake.distance 0): Fig. 6 draws the whole wake
    - {motion.free: [x, z], flow.u_inf: 10.0, solver.far_wake.distance: 0.0}
    - {motion.free: [x, z], flow.u_inf: 20.0, solver.dt: 1.0e-3, solver.far_wake.distance: 0.0}
    - {motion.free: [x, z], flow.u_inf: 30.0, solver.dt: 1.0e-3, solver.far_wake.distance: 0.0}
    # Figs. 5, 6: with pitch, u = 10, 15 m/s (steady alpha 5.96 deg, Hz 0.0167 m at 10)
    - {flow.u_inf: 10.0, solver.far_wake.distance: 0.0}
    - {flow.u_inf: 15.0, solver.far_wake.distance: 0.0}
    # Figs. 7-9: impulses from the steady state at 10 m/s
    - {motion.initial.Hz: 0.0167, motion.initial.alpha_deg: 5.96, motion.initial.Gamma_b: -3.2620,
       motion.initial.Hx_dot: 2.0}
    - {motion.initial.Hz: 0.0167, motion.initial.alpha_deg: 5.96, motion.initial.Gamma_b: -3.2620,
       motion.initial.Hz_dot: 2.0}
    # coarse speed sweep about alpha_e = 0, 1 deg perturbation: damping falls to zero at flutter
    - {section.equilibrium.alpha_deg: 0.0, motion.initial.alpha_deg: 1.0, flow.u_inf: 5.0}
    - {section.equilibrium.alpha_deg: 0.0, motion.initial.alpha_deg: 1.0, flow.u_inf: 10.0}
    - {section.equilibrium.alpha_deg: 0.0, motion.initial.alpha_deg: 1.0, flow.u_inf: 15.0}
    - {section.equilibrium.alpha_deg: 0.0, motion.initial.alpha_deg: 1.0, flow.u_inf: 20.0}
    - {section.equilibrium.alpha_deg: 0.0, motion.initial.alpha_deg: 1.0, flow.u_inf: 22.5}
    - {section.equilibrium.alpha_deg: 0.0, motion.initial.alpha_deg: 1.0, flow.u_inf: 25.0}
