// `wakesweep linear CASE.yaml`: the linear reference of a case's section (Theodorsen
// aerodynamics): flutter by the exact p method and by p-k, divergence, and the p-method
// eigenvalues at the case's speed (about the static equilibrium when the springs are
// nonlinear), and the describing function's limit cycles there.
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/model/describing_function.hpp"
#include "wakesweep/model/flutter.hpp"

#include <fmt/core.h>

#include <cmath>
#include <string>
#include <variant>

namespace {

// Nonlinear springs: the static equilibrium the eigenvalues above are linearised about, and
// every limit cycle the describing function predicts at the case's speed.
void print_nonlinear(const wakesweep::model::CaseSpec& spec) {
    using namespace wakesweep;
    constexpr double deg = 180.0 / 3.14159265358979323846;
    const model::StaticEquilibrium eq = model::static_equilibrium(spec, spec.flow.u_inf);
    if (eq.exists)
        fmt::print("static equilibrium at u_inf (linear aerodynamics): alpha - alpha_e = {:.6g} "
                   "deg, Hz - Hz_e = {:.6g} m, tangent stiffness pitch {:.6g}, plunge {:.6g}\n",
                   eq.alpha * deg, eq.Hz, eq.pitch_stiffness, eq.plunge_stiffness);
    else
        fmt::print("static equilibrium at u_inf: none within the divergence guard\n");
    const auto lcos = model::describing_function_lcos(spec, spec.flow.u_inf);
    if (lcos.empty())
        fmt::print("describing function: no limit cycle at u_inf (or not modelled: pitch locked, "
                   "z.cubic != 0, freeplay offset != 0)\n");
    for (const model::LimitCycle& lc : lcos)
        fmt::print("describing function: LCO amplitude {:.6g} deg, frequency {:.6g} Hz, "
                   "equivalent stiffness {:.6g}, {}\n",
                   lc.amplitude * deg, lc.frequency_hz, lc.stiffness,
                   lc.stable ? "stable" : "unstable");
}

wakesweep::cli::CommandRunner add_linear(CLI::App& app) {
    auto input = std::make_shared<std::string>();
    CLI::App* sub = app.add_subcommand(
        "linear", "Print the linear flutter and divergence speeds of a case's section");
    sub->add_option("CASE", *input, "case file (YAML)")->required()->check(CLI::ExistingFile);
    return [input]() -> int {
        using namespace wakesweep;
        model::CaseSpec spec;
        try {
            spec = io::load_case_file(*input);
        } catch (const io::InputError& e) {
            fmt::print(stderr, "{}\n", e.what());
            return cli::k_exit_bad_input;
        }
        spec.motion.type =
            model::MotionType::aeroelastic; // the section's linear theory in any case
        const auto ts = model::typical_section(spec);
        fmt::print(
            "section: mu_c = {:.6g}, r_alpha^2 = {:.6g}, omega_h/omega_alpha = {:.6g}, a = {}, "
            "x_alpha = {}\n",
            ts.mu_c, ts.r_alpha2, ts.omega_ratio, ts.a, ts.x_alpha);
        for (const auto& [name, value] : io::linear_attributes(spec))
            fmt::print("{:34} {}\n", name,
                       std::holds_alternative<double>(value)
                           ? fmt::format("{:.6g}", std::get<double>(value))
                           : std::get<std::string>(value));
        fmt::print("p-method eigenvalues at u_inf = {} m/s:\n", spec.flow.u_inf);
        for (const auto& m : model::p_method_eigenvalues(spec, spec.flow.u_inf))
            fmt::print("  {:6}  decay rate {:10.6g} 1/s  frequency {:10.6g} Hz\n",
                       m.kind == model::ModeKind::pitch ? "pitch" : "plunge", m.decay_rate,
                       m.frequency_hz);
        if (!model::is_linear(spec.section.nonlinear)) print_nonlinear(spec);
        return cli::k_exit_ok;
    };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("linear", add_linear)
