# expect: 4:22
# message: duplicate key 'section.damping.x' (first given at 4:13)
section:
  damping: {x: 0.01, x: 0.02}
