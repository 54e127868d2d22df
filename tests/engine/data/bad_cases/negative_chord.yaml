# expect: 4:10
# message: section.chord must be > 0, got -1 | expected a finite number > 0
section:
  chord: -1
