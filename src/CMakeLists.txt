# One library per layer, model <- study <- io, and the executable (cli) on top
# (docs/architecture.md). The link dependencies are the include rules: each library's include
# root holds its own headers only (build/layers/<layer>/wakesweep/<layer>, a link to
# include/wakesweep/<layer>), and a layer sees only its own root and those of the layers it
# links, so `#include "wakesweep/io/..."` in study (or study/io in model) does not compile.
# Third-party libraries follow the same rule: model links Eigen and OpenMP only, study adds
# fmt (and MPI in mpi_farm.cpp), io adds yaml-cpp and HDF5 (tests/include_rules.sh checks the
# headers of those that sit in /usr/include for everyone).
# Sources are globbed per layer so that adding a file does not need an edit here.
file(GLOB WAKESWEEP_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
file(GLOB WAKESWEEP_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
file(GLOB WAKESWEEP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
list(FILTER WAKESWEEP_STUDY_SOURCES EXCLUDE REGEX ".*/mpi_farm\\.cpp$")

set(WAKESWEEP_LAYER_ROOT ${PROJECT_BINARY_DIR}/layers)
# build/layers/<layer>/wakesweep/<layer> -> include/wakesweep/<layer>
function(wakesweep_layer_root layer)
  file(MAKE_DIRECTORY ${WAKESWEEP_LAYER_ROOT}/${layer}/wakesweep)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/include/wakesweep/${layer}
       ${WAKESWEEP_LAYER_ROOT}/${layer}/wakesweep/${layer} SYMBOLIC)
endfunction()
foreach(layer model study io cli)
  wakesweep_layer_root(${layer})
endforeach()

add_library(wakesweep_model ${WAKESWEEP_MODEL_SOURCES})
# The per-vortex complex arithmetic of a wake evaluation (conformal map, velocities) inline,
# with range reduction but without the C99 NaN/infinity recovery of libgcc's __divdc3 (a call
# each; 0.3 ms of a 1.8-ms evaluation at N = 3000), sqrt without its errno branch and
# comparisons free to be if-converted (nothing reads errno or the FP exception flags; both
# stop the per-vortex loops, e.g. the inverse map's, from vectorising; values are unchanged).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/model/aerodynamics.cpp
                            PROPERTIES COMPILE_OPTIONS "-fcx-fortran-rules;-fno-math-errno;-fno-trapping-math")
target_include_directories(wakesweep_model PUBLIC $<BUILD_INTERFACE:${WAKESWEEP_LAYER_ROOT}/model>)
target_compile_features(wakesweep_model PUBLIC cxx_std_20)
target_link_libraries(wakesweep_model PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE wakesweep_warnings wakesweep_sanitize)
if(NOT WAKESWEEP_AVX512)
  # The vortex-sum kernel then has AVX2 and baseline clones only (no AVX-512 code emitted).
  target_compile_definitions(wakesweep_model PRIVATE WAKESWEEP_NO_AVX512=1)
endif()
# wake_sums: the per-vortex square roots of its setup vectorise (no errno to set; its
# arguments are positive).
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/model/wake_sums.cpp
                            PROPERTIES COMPILE_OPTIONS -fno-math-errno)

add_library(wakesweep_study ${WAKESWEEP_STUDY_SOURCES})
target_include_directories(wakesweep_study PUBLIC $<BUILD_INTERFACE:${WAKESWEEP_LAYER_ROOT}/study>)
target_link_libraries(wakesweep_study PUBLIC wakesweep_model
                      PRIVATE fmt::fmt wakesweep_warnings wakesweep_sanitize)
if(WAKESWEEP_HAVE_MPI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_farm.cpp)
  target_sources(wakesweep_study PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_farm.cpp)
  target_link_libraries(wakesweep_study PRIVATE MPI::MPI_C)
  target_compile_definitions(wakesweep_study PUBLIC WAKESWEEP_HAVE_MPI=1)
endif()

add_library(wakesweep_io ${WAKESWEEP_IO_SOURCES})
target_include_directories(wakesweep_io
  PUBLIC $<BUILD_INTERFACE:${WAKESWEEP_LAYER_ROOT}/io>
  PRIVATE $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>) # wakesweep/git_commit.h
target_link_libraries(wakesweep_io PUBLIC wakesweep_study
  PRIVATE yaml-cpp fmt::fmt HDF5::HDF5 hdf5::hdf5_hl wakesweep_warnings wakesweep_sanitize)
target_compile_definitions(wakesweep_io PRIVATE WAKESWEEP_VERSION="${PROJECT_VERSION}")
# The git commit of the sources, refreshed at every build (io/provenance.cpp includes it).
add_custom_target(wakesweep_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${PROJECT_BINARY_DIR}/include/wakesweep/git_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/include/wakesweep/git_commit.h
  COMMENT "wakesweep: git commit of the sources" VERBATIM)
add_dependencies(wakesweep_io wakesweep_git_commit)

# Everything below the command line, for tests and benchmarks.
add_library(wakesweep INTERFACE)
add_library(wakesweep::wakesweep ALIAS wakesweep)
target_link_libraries(wakesweep INTERFACE wakesweep_io)

file(GLOB WAKESWEEP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(WAKESWEEP_CLI_SOURCES)
  add_executable(wakesweep_cli ${WAKESWEEP_CLI_SOURCES})
  set_target_properties(wakesweep_cli PROPERTIES OUTPUT_NAME wakesweep RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_include_directories(wakesweep_cli PRIVATE ${WAKESWEEP_LAYER_ROOT}/cli)
  target_link_libraries(wakesweep_cli PRIVATE wakesweep_io CLI11::CLI11 fmt::fmt yaml-cpp HDF5::HDF5 wakesweep_warnings wakesweep_sanitize)
  if(WAKESWEEP_HAVE_MPI)
    target_link_libraries(wakesweep_cli PRIVATE MPI::MPI_C)
  endif()
endif()
