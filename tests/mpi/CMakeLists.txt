# MPI tests: `mpirun --oversubscribe -np 3 wakesweep run ...` against a `-j 1` run, compared
# dataset by dataset, bit for bit (run_mpi_test.sh). Only with an MPI build.
if(NOT WAKESWEEP_HAVE_MPI)
  return()
endif()
find_program(WAKESWEEP_MPIRUN NAMES mpirun mpiexec)
if(NOT WAKESWEEP_MPIRUN)
  message(STATUS "mpirun not found: MPI tests not registered")
  return()
endif()

add_executable(wakesweep_compare_cases compare_cases.cpp)
target_link_libraries(wakesweep_compare_cases PRIVATE wakesweep HDF5::HDF5 wakesweep_warnings
                      wakesweep_sanitize)

foreach(mode identical sigterm flutter bifurcation)
  add_test(NAME mpi/${mode}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_mpi_test.sh ${mode}
                   $<TARGET_FILE:wakesweep_cli> $<TARGET_FILE:wakesweep_compare_cases>
                   ${CMAKE_CURRENT_SOURCE_DIR}/study.yaml ${CMAKE_CURRENT_BINARY_DIR}/${mode})
  set_tests_properties(mpi/${mode} PROPERTIES
    LABELS mpi TIMEOUT 300
    ENVIRONMENT "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1")
endforeach()
