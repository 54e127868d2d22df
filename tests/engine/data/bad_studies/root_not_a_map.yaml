# expect: 3:1
# message: the study must be a map, got a list | expected a map with the keys study (optional), base, sweep
- base
- sweep
