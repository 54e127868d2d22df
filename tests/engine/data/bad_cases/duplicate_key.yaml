# expect: 6:3
# message: duplicate key 'section.chord' (first given at 4:3) | expected each key at most once
section:
  chord: 1.0
  sigma: 0.1
  chord: 2.0
