#include "wakesweep/io/run_case.hpp"

#include "wakesweep/io/config.hpp"
#include "wakesweep/model/linear_reference.hpp"
#include "wakesweep/model/simulation.hpp"

#include <exception>
#include <optional>

namespace wakesweep::io {

std::vector<std::pair<std::string, AttributeValue>>
linear_attributes(const model::LinearReference& linear) {
    std::vector<std::pair<std::string, AttributeValue>> out;
    model::visit_linear_reference(linear, [&](const char* name, const char*, double value) {
        out.emplace_back(std::string("linear.") + name, value);
    });
    return out;
}

std::vector<std::pair<std::string, AttributeValue>> linear_attributes(const model::CaseSpec& spec) {
    // Linear theory belongs to a section on springs; a prescribed motion has none.
    const std::optional<model::LinearReference> linear = model::linear_reference(spec);
    return linear ? linear_attributes(*linear)
                  : std::vector<std::pair<std::string, AttributeValue>>{};
}

model::CaseOutcome run_case_to_file(const model::CaseSpec& spec, const std::string& path,
                                    const RunCaseOptions& options) {
    CaseWriterOptions wopt;
    wopt.durable = options.durable;
    wopt.gust_velocity = spec.gust.type != model::GustType::none;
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
