// Must NOT compile with the study layer's include roots (its own and model's): study sees
// no io. The test passes when the compiler reports the missing header.
#include "wakesweep/io/study_config.hpp"
#include "wakesweep/study/doe.hpp"
