#include "wakesweep/io/study_case.hpp"

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/provenance.hpp"
#include "wakesweep/io/run_case.hpp"
#include "wakesweep/model/simulation.hpp"
#include "wakesweep/study/metrics.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <optional>

namespace wakesweep::io {

namespace {

// Streams into the case file and keeps the histories for the metrics.
class Tee final : public model::Observer {
  public:
    Tee(model::Observer& a, model::Observer& b) : m_a(a), m_b(b) {}
    void history(const model::HistorySample& s) override {
        m_a.history(s);
        m_b.history(s);
    }
    void wake(const model::WakeSnapshot& s) override {
        m_a.wake(s);
        m_b.wake(s);
    }

  private:
    model::Observer& m_a;
    model::Observer& m_b;
};

} // namespace

bool resumable_case_file(const std::string& path, const std::string& hash,
                         const model::CaseSpec& spec) noexcept {
    try {
        const CaseFileInfo info = read_case_info(path);
        if (!info.ok || info.status != "interrupted") return false;
        const auto stored_hash = info.strings.find("case_hash");
        if (stored_hash == info.strings.end() || stored_hash->second != hash) return false;
        if (stored_build_id(path) != build_id()) return false;
        const RestartSource source = load_restart_source(path);
        model::CaseSpec a = source.spec, b = spec;
        a.solver.threads = b.solver.threads = 0; // the thread plan of a run, not the case
        if (to_yaml(a) != to_yaml(b)) return false;
        return model::restart_conflict(source.spec, source.checkpoint, spec).empty();
    } catch (...) {
        return false;
    }
}

study::CaseResult run_study_case(const model::CaseSpec& spec, const std::string& path,
                                 const StudyCaseLabel& label, const std::atomic<bool>* stop,
                                 bool durable, bool resume, const model::Checkpoint* restart,
                                 const std::string& restart_from) {
    study::CaseResult result;
    result.index = label.index;
    // Decided before the writer exists; the interrupted file stays at `path` until the rename
    // replaces it, so a run killed while resuming resumes from it again.
    const bool resuming = resume && resumable_case_file(path, label.id, spec);
    std::unique_ptr<CaseWriter> writer;
    try {
        CaseWriterOptions options;
        options.durable = durable;
        options.gust_velocity = spec.gust.type != model::GustType::none;
        writer = std::make_unique<CaseWriter>(path, options);
    } catch (const std::exception& e) {
        result.status = model::CaseStatus::failed;
        result.message = std::string("cannot write the case file: ") + e.what();
        return result;
    }
    study::HistoryRecorder recorder;
    Tee tee(*writer, recorder);
    model::CaseOutcome outcome;
    model::Checkpoint resumed_from; // the interrupted run's state, when resuming
    const auto t0 = std::chrono::steady_clock::now();
    try {
        model::Simulation simulation(spec);
        if (resuming) {
            replay_case_file(path, tee);
            resumed_from = read_checkpoint(path);
            simulation.restart_from(resumed_from);
        } else if (restart != nullptr) {
            simulation.restart_from(*restart);
        }
        outcome = simulation.run(tee, stop);
        writer->set_checkpoint(simulation.checkpoint());
    } catch (const WriteError& e) {
        // The writer has removed its .part: no file, so a resume runs the case again.
        result.wall_time =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        result.status = model::CaseStatus::failed;
        result.message = std::string("cannot write the case file: ") + e.what();
        return result; // metrics all NaN
    } catch (const std::exception& e) {
        outcome.status = model::CaseStatus::failed;
        outcome.message = std::string("simulation error: ") + e.what();
    }
    result.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    result.status = outcome.status;
    result.message = outcome.message;
    result.steps = outcome.steps;
    try {
        CaseMetadata meta;
        meta.config = to_yaml(spec);
        meta.parameters = flatten(spec);
        // The linear reference, computed once: the linear.* attributes and the metrics' copy.
        std::optional<model::LinearReference> linear;
        try {
            linear = model::linear_reference(spec);
        } catch (const std::exception&) {
            linear.reset(); // no linear reference for this section: the case stands
        }
        if (linear) meta.attributes = linear_attributes(*linear);
        result.metrics = study::compute_metrics(spec, recorder.histories(),
                                                linear.value_or(model::LinearReference{}));
        meta.attributes.emplace_back("case_id", label.id);
        meta.attributes.emplace_back("case_hash", label.id);
        meta.attributes.emplace_back("case_index", static_cast<double>(label.index));
        meta.attributes.emplace_back("study", label.study);
        meta.attributes.emplace_back("wall_time", result.wall_time);
        study::visit_metrics(result.metrics, [&](const study::MetricInfo& m, double value) {
            meta.attributes.emplace_back(std::string("metrics.") + m.name, value);
        });
        if (restart != nullptr) { // the state it continued (a continuation step)
            meta.attributes.emplace_back("restart.from", restart_from);
            meta.attributes.emplace_back("restart.time", restart->time);
            meta.attributes.emplace_back("restart.step", static_cast<double>(restart->step));
        }
        if (resuming) { // where this run took the case over (the datasets are the same)
            meta.attributes.emplace_back("resume.step", static_cast<double>(resumed_from.step));
            meta.attributes.emplace_back("resume.time", resumed_from.time);
        }
        writer->finish(outcome, meta);
    } catch (const std::exception& e) {
        writer->abort();
        result.status = model::CaseStatus::failed;
        result.message = std::string("cannot write the case file: ") + e.what();
    }
    return result;
}

std::optional<study::CaseResult> read_study_case(const std::string& path, std::size_t index,
                                                 const std::string& hash) noexcept {
    try {
        const CaseFileInfo info = read_case_info(path);
        if (!info.ok) return std::nullopt;
        const auto stored_hash = info.strings.find("case_hash");
        if (stored_hash == info.strings.end() || stored_hash->second != hash) return std::nullopt;
        const std::optional<model::CaseStatus> status = study::parse_status(info.status);
        if (!status) return std::nullopt;
        study::CaseResult r;
        r.index = index;
        r.status = *status;
        r.message = info.message;
        const auto number = [&](const std::string& name) {
            const auto it = info.numbers.find(name);
            return it == info.numbers.end() ? std::numeric_limits<double>::quiet_NaN() : it->second;
        };
        r.wall_time = number("wall_time");
        const double steps = number("steps");
        r.steps = std::isfinite(steps) ? static_cast<std::int64_t>(steps) : 0;
        study::visit_metrics(r.metrics, [&](const study::MetricInfo& m, double& value) {
            value = number(std::string("metrics.") + m.name);
        });
        return r;
    } catch (...) {
        return std::nullopt;
    }
}

} // namespace wakesweep::io
