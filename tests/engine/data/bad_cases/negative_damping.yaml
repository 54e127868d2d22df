# expect: 4:32
# message: section.damping.alpha must be >= 0, got -0.01
section:
  damping: {x: 0, z: 0, alpha: -0.01}
