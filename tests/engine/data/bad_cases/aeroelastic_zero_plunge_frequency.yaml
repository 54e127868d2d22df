# expect: 4:11
# message: section.f_z_hz must be > 0 in an aeroelastic case with z in motion.free, got 0
section:
  f_z_hz: 0
motion:
  type: aeroelastic
  free: [z, alpha]
