# expect: 5:9
# message: invalid YAML: illegal map value
section:
  chord: 1.0
   sigma: 0.1
