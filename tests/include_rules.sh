#!/usr/bin/env bash
# Enforces the module layering of docs/architecture.md: model sees no YAML/HDF5/MPI/printing,
# study sees no io. Exits non-zero and names the offending lines.
set -u
root=${1:-.}
fail=0
check() { # folder, forbidden regex, why
  local hits
  hits=$(grep -RnE "$2" "$root/include/wakesweep/$1" "$root/src/$1" 2>/dev/null)
  if [ -n "$hits" ]; then echo "layering: $1 must not use $3:"; echo "$hits"; fail=1; fi
}
check model '#include *[<"](yaml-cpp|hdf5|H5|mpi\.h|fmt/|iostream|cstdio|wakesweep/(io|study|cli)/)' "YAML, HDF5, MPI, printing or upper layers"
check model '(std::cout|std::cerr|printf\()' "printing"
check study '#include *[<"](yaml-cpp|hdf5|H5|wakesweep/(io|cli)/)' "io, YAML or HDF5"
hits=$(grep -RnE '#include *[<"]mpi\.h' "$root/src/study" "$root/include/wakesweep/study" 2>/dev/null | grep -v 'src/study/mpi_farm.cpp')
if [ -n "$hits" ]; then echo "layering: mpi.h only in src/study/mpi_farm.cpp:"; echo "$hits"; fail=1; fi
exit $fail
