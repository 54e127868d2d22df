#pragma once
// A check of the case schema that the study parser needs besides parse_case (private to io).

#include <yaml-cpp/yaml.h>

#include <string>
#include <vector>

namespace wakesweep::io::detail {

// Checks the values that a case tree (a study's base) gives for `keys` by the rules of each
// key (type, finite, range), as parse_case would: the sweep overrides them, so no case reads
// them, and a NaN or a wrong value there would otherwise pass unseen. Keys that the tree does
// not give, or whose groups are not maps, are skipped (parse_case and apply_override report
// those). Throws InputError at the value.
void check_case_values(const YAML::Node& tree, const std::vector<std::string>& keys,
                       const std::string& file);

} // namespace wakesweep::io::detail
