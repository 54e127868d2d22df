# A cheap flutter study for the plumbing tests (engine: test_study_cli.cpp, MPI:
# run_mpi_test.sh flutter, pytest: postprocess/tests/test_study.py): flat wake, 625 steps
# per evaluation, two boundary points; about a second on 2 cores. The physics of the search
# is validated in tests/validation/test_flutter_boundary.cpp.
study: {name: flat_flutter}
base:
  motion: {type: aeroelastic, initial: {alpha_deg: 0.5}}
  solver: {dt: 4.0e-3, t_end: 2.5, wake: flat}
  output: {wake_every: 0}
sweep:
  grid: {section.mu: [0.05, 0.04]}
flutter: {speed: {min: 18.0, max: 30.0}, tolerance: 0.03}
