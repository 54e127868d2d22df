#pragma once
// Case identity. A case is named by a hash of its canonical parameters (the idea of signac's
// job id: the parameters define the job, so their hash names it), so the same case gets the
// same id in every run, whatever the order of the YAML keys, the position of the case in the
// sweep or the way it is scheduled, and a resume recognises its file.
//
// Canonical text (version 1):
//   "wakesweep-case-v1\n" followed by "KEY=VALUE\n" for every identity parameter, sorted by
//   KEY (bytewise), where the parameters are io::canonical_parameters(spec) (dotted key ->
//   canonical value text, e.g. "flow.u_inf=20.0") and the identity parameters are all of them
//   but output.* (storage cadence) and solver.threads (the kernel is deterministic for any
//   thread count, and the scheduler sets it).
// Hash: FNV-1a 64 (Fowler-Noll-Vo; offset basis 0xcbf29ce484222325, prime 0x100000001b3)
// of the canonical text's bytes, written as 16 lowercase hex digits. The case id is that
// hash; the case's index in the sweep is for display only. Two different canonical texts of
// one study hashing alike are reported as an error by the input layer (probability ~ n^2/2^65
// for n cases: 3e-8 for a million).

#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wakesweep::study {

// Dotted key -> canonical value text, as io::canonical_parameters returns them.
using Parameters = std::vector<std::pair<std::string, std::string>>;

inline constexpr std::string_view k_case_hash_version = "wakesweep-case-v1";

// FNV-1a 64 of the bytes of `text`.
std::uint64_t fnv1a_64(std::string_view text);
// 16 lowercase hex digits, most significant first.
std::string hex64(std::uint64_t value);
// Whether `key` takes part in the identity (false for output.* and solver.threads).
bool is_identity_key(std::string_view key);
// The canonical text above.
std::string canonical_text(const Parameters& parameters);
// hex64(fnv1a_64(canonical_text(parameters))).
std::string case_hash(const Parameters& parameters);

} // namespace wakesweep::study
