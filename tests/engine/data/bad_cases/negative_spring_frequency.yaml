# expect: 4:11
# message: section.f_x_hz must be >= 0, got -12.5
section:
  f_x_hz: -12.5
