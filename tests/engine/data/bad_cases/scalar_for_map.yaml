# expect: 3:10
# message: 'section' must be a map, got '1.0' | expected a map with keys chord, sigma
section: 1.0
