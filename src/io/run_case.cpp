#include "wakesweep/io/run_case.hpp"

#include "wakesweep/io/config.hpp"
#include "wakesweep/model/simulation.hpp"

#include <exception>

namespace wakesweep::io {

std::vector<std::pair<std::string, AttributeValue>> linear_attributes(const model::CaseSpec&) {
    return {};
}

model::CaseOutcome run_case_to_file(const model::CaseSpec& spec, const std::string& path,
                                    const RunCaseOptions& options) {
    CaseWriterOptions wopt;
    wopt.durable = options.durable;
    CaseWriter writer(path, wopt);
    model::CaseOutcome outcome;
    try {
        model::Simulation sim(spec);
        outcome = sim.run(writer, options.stop);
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
