include(Catch)
add_library(wakesweep_catch_main STATIC ${CMAKE_CURRENT_SOURCE_DIR}/catch_main.cpp)
target_link_libraries(wakesweep_catch_main PUBLIC Catch2::Catch2)

# One executable per suite; each *.cpp of a suite folder is a part of it.
function(wakesweep_suite name folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(${name} ${sources})
  # PROJECT_SOURCE_DIR: a test may check against a private table ("src/io/history_columns.hpp").
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE wakesweep wakesweep_catch_main yaml-cpp fmt::fmt HDF5::HDF5
                        wakesweep_warnings wakesweep_sanitize)
  target_compile_definitions(${name} PRIVATE
    WAKESWEEP_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    WAKESWEEP_BINARY_DIR="${PROJECT_BINARY_DIR}"
    WAKESWEEP_CLI="$<TARGET_FILE:wakesweep_cli>")
  catch_discover_tests(${name} TEST_PREFIX "${folder}/" PROPERTIES LABELS ${folder})
endfunction()

wakesweep_suite(unit_tests unit)
# The FMM tests (accuracy, bit identity for 1 and 2 threads, the core) again with each lower
# instruction set forced (WAKESWEEP_ISA, vortex_sums.hpp): every build of the kernels is tested
# on an AVX-512 machine too; on a machine without one the best build below it runs.
foreach(isa x86-64-v3 default)
  add_test(NAME unit/fmm_isa_${isa} COMMAND unit_tests "[fmm],[core]")
  set_tests_properties(unit/fmm_isa_${isa} PROPERTIES ENVIRONMENT WAKESWEEP_ISA=${isa}
                       LABELS unit)
endforeach()
# The same for wake_sums (its fused-pass crossover is per instruction set) and for the wake
# evaluator's per-vortex loops (aerodynamics.cpp, per ISA like the sums).
foreach(isa x86-64-v3 default)
  add_test(NAME unit/wake_sums_isa_${isa} COMMAND unit_tests "[wake_sums]")
  set_tests_properties(unit/wake_sums_isa_${isa} PROPERTIES ENVIRONMENT WAKESWEEP_ISA=${isa}
                       LABELS unit)
  add_test(NAME unit/wake_eval_isa_${isa} COMMAND unit_tests "[wake_eval],[loads]")
  set_tests_properties(unit/wake_eval_isa_${isa} PROPERTIES ENVIRONMENT WAKESWEEP_ISA=${isa}
                       LABELS unit)
endforeach()
wakesweep_suite(validation_tests validation)
wakesweep_suite(engine_tests engine)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/CMakeLists.txt)
  add_subdirectory(mpi)
endif()
# No test name may hold ';' (test_names.sh says why).
add_test(NAME test_names COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/test_names.sh
         $<TARGET_FILE:unit_tests> $<TARGET_FILE:validation_tests> $<TARGET_FILE:engine_tests>)
set_tests_properties(test_names PROPERTIES LABELS unit)
# jobs/ cluster scripts against stub sbatch/srun/qsub/mpirun (and the real binary under srun).
add_test(NAME jobs_scripts COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/jobs/test_jobs.sh
         ${PROJECT_SOURCE_DIR} $<TARGET_FILE:wakesweep_cli>)
set_tests_properties(jobs_scripts PROPERTIES LABELS jobs TIMEOUT 120)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.sh)
  add_test(NAME include_rules COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/include_rules.sh ${PROJECT_SOURCE_DIR})
endif()
# The layer include roots of src/CMakeLists.txt: an upward include does not compile (the
# compiler's message names the header it cannot find).
foreach(probe model_includes_io:model:wakesweep/io/config.hpp
              study_includes_io:model,study:wakesweep/io/study_config.hpp)
  string(REPLACE ":" ";" parts ${probe})
  list(GET parts 0 file)
  list(GET parts 1 layers)
  list(GET parts 2 header)
  string(REPLACE "," ";" layers ${layers})
  set(flags)
  foreach(layer ${layers})
    list(APPEND flags -I${PROJECT_BINARY_DIR}/layers/${layer})
  endforeach()
  add_test(NAME layers/${file}
           COMMAND ${CMAKE_CXX_COMPILER} -std=c++20 -fsyntax-only ${flags}
                   ${CMAKE_CURRENT_SOURCE_DIR}/layers/${file}.cpp)
  set_tests_properties(layers/${file} PROPERTIES LABELS layers
                       PASS_REGULAR_EXPRESSION "${header}: No such file")
endforeach()
