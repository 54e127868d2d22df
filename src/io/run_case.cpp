#include "wakesweep/io/run_case.hpp"

#include "wakesweep/io/config.hpp"
#include "wakesweep/model/describing_function.hpp"
#include "wakesweep/model/flutter.hpp"
#include "wakesweep/model/simulation.hpp"

#include <exception>

namespace wakesweep::io {

std::vector<std::pair<std::string, AttributeValue>> linear_attributes(const model::CaseSpec& spec) {
    // Linear theory belongs to a section on springs; a prescribed motion has none.
    if (spec.motion.type != model::MotionType::aeroelastic) return {};
    const model::LinearResults r = model::linear_results(spec);
    const model::TypicalSection ts = model::typical_section(spec);
    const model::FlutterPoint pk = model::flutter_pk(ts);
    const double scale = ts.b * ts.omega_alpha; // reduced speed -> m/s
    const model::PredictedLco lco = model::predicted_lco(spec);
    return {
        {"linear.flutter_speed", r.flutter_speed},
        {"linear.flutter_frequency_hz", r.flutter_frequency_hz},
        {"linear.flutter_reduced_frequency", r.flutter_reduced_frequency},
        {"linear.flutter_speed_pk", pk.speed * scale},
        {"linear.flutter_frequency_hz_pk",
         pk.frequency * ts.omega_alpha / (2.0 * 3.14159265358979323846)},
        {"linear.divergence_speed", r.divergence_speed},
        {"linear.plunge_decay_rate", r.plunge_decay_rate},
        {"linear.plunge_frequency_hz", r.plunge_frequency_hz},
        {"linear.pitch_decay_rate", r.pitch_decay_rate},
        {"linear.pitch_frequency_hz", r.pitch_frequency_hz},
        {"linear.lco_amplitude_deg", lco.amplitude_deg},
        {"linear.lco_frequency_hz", lco.frequency_hz},
    };
}

model::CaseOutcome run_case_to_file(const model::CaseSpec& spec, const std::string& path,
                                    const RunCaseOptions& options) {
    CaseWriterOptions wopt;
    wopt.durable = options.durable;
    CaseWriter writer(path, wopt);
    model::CaseOutcome outcome;
    try {
        model::Simulation sim(spec);
        if (options.restart != nullptr) sim.restart_from(*options.restart);
        outcome = sim.run(writer, options.stop);
        writer.set_checkpoint(sim.checkpoint());
    } catch (const std::exception& e) {
        outcome.status = model::CaseStatus::failed;
        outcome.message = std::string("simulation error: ") + e.what();
    }
    CaseMetadata meta;
    meta.config = to_yaml(spec);
    meta.parameters = flatten(spec);
    meta.attributes = linear_attributes(spec);
    meta.attributes.insert(meta.attributes.end(), options.attributes.begin(),
                           options.attributes.end());
    writer.finish(outcome, meta);
    return outcome;
}

} // namespace wakesweep::io
