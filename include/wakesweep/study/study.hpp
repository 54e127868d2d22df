#pragma once
// A study as the engine sees it: its resolved cases, the limits they were checked against and
// the settings of its kind (a flutter search, a bifurcation map). io/study_config.hpp reads it
// from a study file (io::Study is this type); run_study and run_adaptive work on its cases.

#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/study/bifurcation.hpp"
#include "wakesweep/study/flutter_search.hpp"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace wakesweep::study {

// Resource bounds checked for every case before anything runs (study key `limits:`, every
// entry optional; `run`/`plan --ignore-limits` skips them): a typo such as `t_end: 1e6` stops
// with its position instead of filling the node's memory.
struct StudyLimits {
    std::int64_t max_steps = 1'000'000; // limits.max_steps: t_end/dt of a case [-]
    double max_case_memory_mb = 4096.0; // limits.max_case_memory_mb: study::expected_memory [MB]
    std::size_t max_cases = 1'000'000;  // limits.max_cases: cases of the study (grid product) [-]
};

// One case of a study.
struct StudyCase {
    std::size_t index = 0;          // position in the sweep's expansion order [-]
    model::CaseSpec spec;           // the resolved case
    std::string id;                 // study::case_hash of its parameters: 16 hex digits
    std::vector<std::string> swept; // canonical value text of each swept key (Study order)
};

struct Study {
    std::string file;                       // path of the study file (for messages)
    std::string name;                       // study.name; default: the file name without .yaml
    std::uint64_t seed = 0;                 // study.seed (default seed of lhs) [-]
    std::string description;                // study.description
    std::vector<std::string> swept_keys;    // every swept key, in order of first appearance
    std::vector<std::string> factors;       // one line per factor: "grid flow.u_inf: 26 values"
    std::vector<StudyCase> cases;           // in expansion order (flutter: the boundary points)
    std::optional<FlutterSettings> flutter; // the flutter: block, if any
    std::optional<BifurcationSettings> bifurcation; // the bifurcation: block, if any
    // bifurcation_specs[p][v]: case p of the sweep with the parameter at bifurcation->values[v]
    std::vector<std::vector<model::CaseSpec>> bifurcation_specs;
    StudyLimits limits;         // the limits: block (or the defaults)
    std::size_t case_count = 0; // cases of the study (also when streamed)
    // The resolved study (DIR/study.resolved.yaml): a study file again, with the base case written
    // out in full (every default filled in) and the sweep as given; it gives the same cases.
    std::string resolved_yaml;
};

// Why a boundary point's case cannot be searched: what is wrong and what was expected.
struct PointProblem {
    std::string message;
    std::string expected;
};
// Prepares the case of a flutter boundary point: it must be aeroelastic; its
// section.equilibrium.alpha_deg defaults to 0 (about alpha_e = 0 unless set); it must not start
// at rest at its equilibrium (nothing would move) nor at or beyond flutter.max_alpha_deg from
// it; its divergence guard becomes at most max_alpha_deg. `where` ends the message's subject
// (" (case #3 of the sweep: ...)" or ""). nullopt when the point is fine.
std::optional<PointProblem> prepare_flutter_point(model::CaseSpec& spec,
                                                  const FlutterSettings& flutter,
                                                  const std::string& where);

} // namespace wakesweep::study
