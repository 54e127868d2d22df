# expect: 6:23
# message: section.f_alpha_hz must be > 0 in an aeroelastic case with alpha in motion.free, got 0
motion:
  free: [alpha]
  type: aeroelastic
section: {f_alpha_hz: 0}
