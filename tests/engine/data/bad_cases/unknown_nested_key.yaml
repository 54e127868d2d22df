# expect: 5:5
# message: unknown key 'section.damping.pitch' | expected one of the keys of 'section.damping': x, z, alpha
section:
  damping:
    pitch: 0.1
