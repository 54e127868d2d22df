# expect: 6:1
# message: cases #0 and #1 of the sweep are the same case (id 70b851fca5bfefde): #1 sets flow.u_inf = 10.0 | expected every case of a study to differ in a key that defines it
base:
  flow: {u_inf: 10.0}
  solver: {dt: 5.0e-3, t_end: 0.05}
sweep:
  grid:
    flow.u_inf: [10, 10.0]
