// `wakesweep linear CASE.yaml`: the linear reference of a case's section (Theodorsen
// aerodynamics): flutter by the exact p method and by p-k, divergence, and the p-method
// eigenvalues at the case's speed.
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/model/flutter.hpp"

#include <fmt/core.h>

#include <cmath>
#include <string>
#include <variant>

namespace {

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
        return cli::k_exit_ok;
    };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("linear", add_linear)
