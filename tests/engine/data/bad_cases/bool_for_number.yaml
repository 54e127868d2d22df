# expect: 4:7
# message: section.mu must be a number, got the boolean 'true'
section:
  mu: true
