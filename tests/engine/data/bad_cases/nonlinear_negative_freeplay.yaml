# expect: 5:39
# message: section.nonlinear.alpha.freeplay_deg must be >= 0, got -0.5
section:
  nonlinear:
    alpha: {cubic: 1.0, freeplay_deg: -0.5}
