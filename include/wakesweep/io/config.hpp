#pragma once
// Case files: YAML <-> model::CaseSpec, with validation and file:line:col errors.
//
// Schema (every key optional, defaults = the struct defaults of
// model/case_spec.hpp; units in the key name where not SI):
//   section: chord sigma mu f_x_hz f_z_hz f_alpha_hz damping.{x z alpha}
//            equilibrium.{Hx Hz alpha_deg}
//   flow:    u_inf beta_deg rho
//   motion:  type free initial.{Hx Hz alpha_deg Hx_dot Hz_dot alpha_dot_deg Gamma_b}
//            pitch.{amplitude_deg frequency_hz phase_deg} plunge.{amplitude frequency_hz phase_deg}
//   solver:  dt t_end wake vortex_core shedding shed_offset divergence.{max_alpha_deg max_H}
//            kernel fmm_tolerance threads far_wake.{distance spacing skip}
//   output:  history_every wake_every
// Enum values are the C++ enumerator names (solver.kernel: direct reference fmm auto, where
// auto is KernelKind::automatic). motion.free is a list of distinct entries of
// x, z, alpha (in any order; [] = nothing moves). The optional keys (section.equilibrium.*,
// solver.shed_offset) accept `null` (or no value) meaning "not set"; to_yaml and flatten write
// an unset optional as `null`, so every key always appears in canonical output.
//
// Strictness (a case file is an experiment record, silent guesses are bugs): unknown and
// duplicate keys, quoted numbers, booleans or non-integers where integers are expected,
// .nan/.inf, out-of-range values, and a second YAML document in the file are all errors.

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "wakesweep/io/input_error.hpp"
#include "wakesweep/model/case_spec.hpp"

namespace wakesweep::io {

// Dotted key -> canonical value string, in schema order.
using Parameters = std::vector<std::pair<std::string, std::string>>;

// Reads and parses a case file. Throws InputError (also when the file cannot be read).
model::CaseSpec load_case_file(const std::string& path);

// Parses a case from a YAML tree; filename is only used in error messages. A null or undefined
// root is the all-defaults case. Throws InputError pointing at the offending node (at the key
// for unknown, duplicate or value-less keys). Nodes without a position (built in code, e.g.
// YAML::Node(2.5)) give messages without LINE:COL.
model::CaseSpec parse_case(const YAML::Node& root, const std::string& filename);

// Parses YAML text (one document). YAML syntax errors become InputError as well.
model::CaseSpec parse_case_text(const std::string& text, const std::string& filename);

// Canonical YAML of a resolved case: every key, schema order, block style, doubles in the
// shortest form that reads back to the same bits, always with a '.' in the mantissa so that
// YAML 1.1 readers (PyYAML) see floats too ("1.0", "0.001", "2.5e-05", "1.0e+16").
// parse_case_text(to_yaml(s), f) reproduces s exactly (for a valid s).
std::string to_yaml(const model::CaseSpec& spec);

// Every key with its canonical value string ("section.sigma" -> "0.1", "section.chord" ->
// "1.0", "output.wake_every" -> "100", "solver.wake" -> "free", "motion.free" ->
// "[x, z, alpha]" (always in this order), unset optional -> "null"), in schema order. Each
// value is valid YAML for its key; the doubles are formatted as in to_yaml.
Parameters flatten(const model::CaseSpec& spec);

// flatten() without the output.* keys: the parameters that define the physics and numerics
// of a case (what the study hashes into a case id; output cadence does not change a case);
// -0.0 is written as 0.0 there, the same case; section.nonlinear.* keys at 0 are left out (the
// linear spring, bit for bit: ids of linear-spring cases are those from before the keys).
Parameters canonical_parameters(const model::CaseSpec& spec);

// Sets dotted_key (e.g. "section.chord") in a case YAML tree to value, creating intermediate
// maps (a null or undefined base or intermediate becomes a map). The value node is shared,
// not copied (yaml-cpp reference semantics): it keeps its position, so an error in a swept
// value points into the file it came from; do not mutate it afterwards. Beware YAML::Clone:
// in yaml-cpp 0.7 it resets every position to 1:1, so take a fresh case tree per case with
// YAML::Load rather than by cloning a loaded one. Does not check the key against the schema
// (use is_case_key). Throws std::invalid_argument for an empty key component, an undefined
// value, or an intermediate node that exists but is not a map.
void apply_override(YAML::Node& base, const std::string& dotted_key, const YAML::Node& value);

// Whether dotted_key is a leaf key of the case schema ("solver.dt": yes; "solver": no).
bool is_case_key(const std::string& dotted_key);

// All leaf keys of the case schema, in schema order.
const std::vector<std::string>& case_keys();

// The schema key closest to a misspelt dotted key (small edit distance, or the same last
// component under another section: "section.dt" -> "solver.dt"); nullopt when none is close.
std::optional<std::string> closest_case_key(const std::string& dotted_key);

} // namespace wakesweep::io
