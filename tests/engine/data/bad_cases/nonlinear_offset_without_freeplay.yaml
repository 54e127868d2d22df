# expect: 6:19
# message: section.nonlinear.alpha.offset_deg = 0.5 needs a freeplay gap, got section.nonlinear.alpha.freeplay_deg = 0.0
section:
  nonlinear:
    alpha:
      offset_deg: 0.5
