# expect: 4:3
# message: section.chord has no value
section:
  chord:
  sigma: 0.1
