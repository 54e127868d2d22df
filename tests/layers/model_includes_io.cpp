// Must NOT compile with the model layer's include root (src/CMakeLists.txt): model sees
// nothing above it. The test passes when the compiler reports the missing header.
#include "wakesweep/io/config.hpp"
#include "wakesweep/model/case_spec.hpp"
