#pragma once
// Provenance of every file wakesweep writes: the program version and the git commit it was
// built from, and the CF global attributes (`Conventions`, `history`), so that a result can be
// traced to the numerics that made it and a resume can tell files of another build apart.

#include "wakesweep/io/hdf5.hpp"

#include <string>

namespace wakesweep::io {

// "0.1.0" (the project version) and the commit ("3a66768c1f2e", "-dirty" appended when
// tracked files differed from it at build time; "unknown" outside a git checkout).
std::string program_version();
// WAKESWEEP_VERSION of this library (the `wakesweep_version` attribute of every file).
std::string library_version();
std::string git_commit();
// What identifies the numerics of this build, stored as attribute `wakesweep_build` and
// compared on resume: "0.1.0+3a66768c1f2e" (version alone when the commit is unknown).
std::string build_id();
// The `--version` text: "wakesweep 0.1.0 (git 3a66768c1f2e)".
std::string version_text();

// Remembers the command line for the `history` attribute (called once by main()).
void set_command_line(int argc, const char* const* argv);
// CF `history` line: "2026-12-17T02:45:00Z wakesweep 0.1.0 (git ...): wakesweep run ...".
std::string history_line();

// The CF version the files follow (CF 1.8: groups and ragged arrays).
inline constexpr const char* k_conventions = "CF-1.8";

// Sets `Conventions`, `history`, `wakesweep_git_commit` and `wakesweep_build` on `holder`
// (a file's root group; `wakesweep_version` is the writer's own attribute).
void write_provenance(const hdf5::AttributeHolder& holder);

// The `wakesweep_build` attribute of a file ("" when it has none: written before it existed,
// or not readable). Never throws.
std::string stored_build_id(const std::string& path) noexcept;

} // namespace wakesweep::io
