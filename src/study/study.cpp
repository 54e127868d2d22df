#include "wakesweep/study/study.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>

namespace wakesweep::study {

std::optional<PointProblem> prepare_flutter_point(model::CaseSpec& spec,
                                                  const FlutterSettings& flutter,
                                                  const std::string& where) {
    if (spec.motion.type != model::MotionType::aeroelastic)
        return PointProblem{fmt::format("a flutter search needs an aeroelastic case{}, got "
                                        "motion.type prescribed",
                                        where),
                            "base with motion.type: aeroelastic"};
    if (!spec.section.equilibrium.alpha_deg) spec.section.equilibrium.alpha_deg = 0.0;
    const model::InitialSpec& i = spec.motion.initial;
    const model::EquilibriumSpec& e = spec.section.equilibrium;
    const bool at_rest = i.alpha_deg == *e.alpha_deg && i.Hz == e.Hz.value_or(i.Hz) &&
                         i.Hx == e.Hx.value_or(i.Hx) && i.Hx_dot == 0.0 && i.Hz_dot == 0.0 &&
                         i.alpha_dot_deg == 0.0 && i.Gamma_b == 0.0 && spec.flow.beta_deg == 0.0;
    if (at_rest)
        return PointProblem{
            fmt::format("the flutter search's case{} starts at rest at its equilibrium "
                        "(alpha_e = {} deg), so its response has nothing to decay from",
                        where, *e.alpha_deg),
            "a small perturbation in base.motion.initial, e.g. alpha_deg: 0.5"};
    if (std::abs(i.alpha_deg - *e.alpha_deg) >= flutter.max_alpha_deg)
        return PointProblem{
            fmt::format("the flutter search's case{} starts {} deg from alpha_e, at or beyond "
                        "flutter.max_alpha_deg = {} deg",
                        where, std::abs(i.alpha_deg - *e.alpha_deg), flutter.max_alpha_deg),
            "a small initial perturbation (or a larger flutter.max_alpha_deg)"};
    spec.solver.divergence.max_alpha_deg =
        std::min(spec.solver.divergence.max_alpha_deg, flutter.max_alpha_deg);
    return std::nullopt;
}

} // namespace wakesweep::study
