# expect: 4:7
# message: section.mu must be > 0, got -0.0
section:
  mu: -0.0
