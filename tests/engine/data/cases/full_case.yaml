# Every key of the case schema, each set to a value different from its default, in an order
# and style (block, flow, comments) unlike the canonical output. Read by
# tests/engine/test_case_config.cpp, which spells out the expected struct field by field.
section:
  chord: 0.5
  sigma: 0.2
  mu: 0.025
  f_x_hz: 10.0
  f_z_hz: 2.0          # plunge
  f_alpha_hz: 4.5
  damping: {x: 0.01, z: 0.02, alpha: 0.03}
  equilibrium: {Hx: 0.001, Hz: -0.002, alpha_deg: 4.0}
flow:
  rho: 1.0
  u_inf: 10
  beta_deg: -2.5
solver:
  t_end: 2.0
  dt: 5.0e-4
  wake: flat
  vortex_core: 0.01
  shedding: fixed_position
  shed_offset: 0.05
  divergence:
    max_alpha_deg: 45
    max_H: 2.5
  kernel: reference
  fmm_tolerance: 1.0e-8
  threads: 2
  far_wake: {distance: 8.0, spacing: 0.2, skip: 1, max_vortices: 40}
motion:
  type: aeroelastic
  free: [alpha, z]
  initial:
    Hx: 0.1
    Hz: -0.1
    alpha_deg: 6
    Hx_dot: 0.5
    Hz_dot: -0.25
    alpha_dot_deg: 3
    Gamma_b: 0.125
  pitch: {amplitude_deg: 2, frequency_hz: 1.5, phase_deg: 90}
  plunge: {amplitude: 0.05, frequency_hz: 3, phase_deg: -45}
gust: {type: harmonic, amplitude: 0.3, length: 4.5, front: 1.25}
output:
  history_every: 5
  wake_every: 0
