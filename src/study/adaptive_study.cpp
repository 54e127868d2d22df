#include "wakesweep/study/adaptive_study.hpp"

#include "byte_buffer.hpp"

#include <cstdint>
#include <stdexcept>

namespace wakesweep::study {

namespace {

// The root's rows on every rank (the root's own are returned as they are).
std::vector<std::optional<CaseResult>> share(std::vector<std::optional<CaseResult>> rows,
                                             MpiFarm* farm) {
    if (farm == nullptr || farm->size() <= 1) return rows;
    const std::string bytes = farm->broadcast(farm->root() ? encode_rows(rows) : std::string());
    if (farm->root()) return rows;
    return decode_rows(bytes);
}

// The rows the client is given: a row the runner did not return counts as interrupted.
std::vector<CaseResult> client_rows(const std::vector<std::optional<CaseResult>>& rows,
                                    std::size_t first) {
    std::vector<CaseResult> out(rows.size());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        if (rows[i]) {
            out[i] = *rows[i];
        } else {
            out[i].status = model::CaseStatus::interrupted;
        }
        out[i].index = first + i;
    }
    return out;
}

} // namespace

// Per row: a present flag (uint8), then the row as the MPI farm sends one (put_result) and its
// measures (a uint64 count and the values).
std::string encode_rows(std::span<const std::optional<CaseResult>> rows) {
    detail::ByteWriter out;
    out.put(static_cast<std::uint64_t>(rows.size()));
    for (const std::optional<CaseResult>& r : rows) {
        out.put(static_cast<std::uint8_t>(r ? 1 : 0));
        if (!r) continue;
        out.put_result(*r);
        out.put(static_cast<std::uint64_t>(r->measures.size()));
        for (const double value : r->measures) out.put(value);
    }
    return out.take();
}

std::vector<std::optional<CaseResult>> decode_rows(const std::string& bytes) {
    detail::ByteReader in(bytes, "decode_rows");
    // Counts are checked against the bytes left (a row takes at least its flag byte, a measure
    // 8 bytes) before they size anything.
    std::vector<std::optional<CaseResult>> rows(in.get_count(1, "rows"));
    for (std::optional<CaseResult>& row : rows) {
        if (in.get<std::uint8_t>() == 0) continue;
        CaseResult r = in.get_result();
        r.measures.resize(in.get_count(sizeof(double), "measures"));
        for (double& value : r.measures) value = in.get<double>();
        row = std::move(r);
    }
    if (!in.at_end()) throw std::runtime_error("decode_rows: trailing bytes");
    return rows;
}

AdaptiveReport run_adaptive(AdaptiveClient& client, const RoundRunner& run_round,
                            const AdaptiveOptions& options) {
    AdaptiveReport report;
    while (report.rounds < options.max_rounds) {
        const std::vector<AdaptiveCase> cases = client.next_round();
        if (cases.empty()) break;
        const std::size_t first = report.evaluations.size();
        for (const AdaptiveCase& c : cases)
            if (c.restart_from && *c.restart_from >= first)
                throw std::logic_error("run_adaptive: a case restarts from a later evaluation");
        RoundRun run = run_round(cases, first);
        ++report.rounds;
        if (run.rows.size() != cases.size())
            run.rows.resize(cases.size()); // not run (an interrupted round on a worker rank)
        std::vector<std::optional<CaseResult>> rows = share(std::move(run.rows), options.farm);
        report.evaluations.insert(report.evaluations.end(), cases.begin(), cases.end());
        report.failed += run.failed;
        if (run.interrupted) {
            report.rows.insert(report.rows.end(), rows.begin(), rows.end());
            report.interrupted = true;
            break;
        }
        client.add_results(client_rows(rows, first));
        report.rows.insert(report.rows.end(), rows.begin(), rows.end());
    }
    return report;
}

} // namespace wakesweep::study
