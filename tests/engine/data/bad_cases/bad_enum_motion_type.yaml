# expect: 4:9
# message: motion.type has unknown value 'aeroelastc' (did you mean 'aeroelastic'?) | expected one of prescribed, aeroelastic
motion:
  type: aeroelastc
