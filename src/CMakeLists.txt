# One library, layered by folder: model (physics, no I/O) <- study <- io <- cli.
# Sources are globbed per module so that adding a file does not need an edit here.
file(GLOB WAKESWEEP_MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/*.cpp)
file(GLOB WAKESWEEP_STUDY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cpp)
file(GLOB WAKESWEEP_IO_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cpp)
list(FILTER WAKESWEEP_STUDY_SOURCES EXCLUDE REGEX ".*/mpi_farm\\.cpp$")

add_library(wakesweep ${WAKESWEEP_MODEL_SOURCES} ${WAKESWEEP_STUDY_SOURCES} ${WAKESWEEP_IO_SOURCES})
add_library(wakesweep::wakesweep ALIAS wakesweep)
target_include_directories(wakesweep PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>)
target_compile_features(wakesweep PUBLIC cxx_std_20)
target_link_libraries(wakesweep
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE yaml-cpp fmt::fmt HDF5::HDF5 hdf5::hdf5_hl wakesweep_warnings wakesweep_sanitize)
target_compile_definitions(wakesweep PRIVATE WAKESWEEP_VERSION="${PROJECT_VERSION}")
# The git commit of the sources, refreshed at every build (io/provenance.cpp includes it).
add_custom_target(wakesweep_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -DOUT=${PROJECT_BINARY_DIR}/include/wakesweep/git_commit.h
          -P ${PROJECT_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${PROJECT_BINARY_DIR}/include/wakesweep/git_commit.h
  COMMENT "wakesweep: git commit of the sources" VERBATIM)
add_dependencies(wakesweep wakesweep_git_commit)
if(NOT WAKESWEEP_AVX512)
  # The vortex-sum kernel then has AVX2 and baseline clones only (no AVX-512 code emitted).
  target_compile_definitions(wakesweep PRIVATE WAKESWEEP_NO_AVX512=1)
endif()

if(WAKESWEEP_HAVE_MPI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_farm.cpp)
  target_sources(wakesweep PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/study/mpi_farm.cpp)
  target_link_libraries(wakesweep PRIVATE MPI::MPI_C)
  target_compile_definitions(wakesweep PUBLIC WAKESWEEP_HAVE_MPI=1)
endif()

file(GLOB WAKESWEEP_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cpp)
if(WAKESWEEP_CLI_SOURCES)
  add_executable(wakesweep_cli ${WAKESWEEP_CLI_SOURCES})
  set_target_properties(wakesweep_cli PROPERTIES OUTPUT_NAME wakesweep RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
  target_link_libraries(wakesweep_cli PRIVATE wakesweep CLI11::CLI11 fmt::fmt yaml-cpp HDF5::HDF5 wakesweep_warnings wakesweep_sanitize)
  if(WAKESWEEP_HAVE_MPI)
    target_link_libraries(wakesweep_cli PRIVATE MPI::MPI_C)
  endif()
endif()
