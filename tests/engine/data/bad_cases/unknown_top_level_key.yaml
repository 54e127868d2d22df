# expect: 4:1
# message: unknown key 'sectoin' (did you mean 'section'?) | expected one of the top-level keys section, flow, motion, solver, gust, output
flow: {u_inf: 10}
sectoin:
  chord: 1.0
