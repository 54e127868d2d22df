#include "wakesweep/study/adaptive_study.hpp"

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <type_traits>

namespace wakesweep::study {

namespace {

template <class T>
void put(std::string& out, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Reader {
  public:
    explicit Reader(const std::string& bytes) : m_bytes(bytes) {}
    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T));
        T value;
        std::memcpy(&value, m_bytes.data() + m_pos, sizeof(T));
        m_pos += sizeof(T);
        return value;
    }
    std::string get_string(std::size_t n) {
        need(n);
        std::string s = m_bytes.substr(m_pos, n);
        m_pos += n;
        return s;
    }
    bool at_end() const { return m_pos == m_bytes.size(); }

  private:
    void need(std::size_t n) const {
        if (m_pos + n > m_bytes.size()) throw std::runtime_error("decode_rows: truncated bytes");
    }
    const std::string& m_bytes;
    std::size_t m_pos = 0;
};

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

std::string encode_rows(std::span<const std::optional<CaseResult>> rows) {
    std::string out;
    put(out, static_cast<std::uint64_t>(rows.size()));
    for (const std::optional<CaseResult>& r : rows) {
        put(out, static_cast<std::uint8_t>(r ? 1 : 0));
        if (!r) continue;
        put(out, static_cast<std::uint64_t>(r->index));
        put(out, static_cast<std::int32_t>(r->status));
        put(out, r->wall_time);
        put(out, r->steps);
        put(out, static_cast<std::uint64_t>(r->message.size()));
        out += r->message;
        visit_metrics(r->metrics, [&](const MetricInfo&, double value) { put(out, value); });
        put(out, static_cast<std::uint64_t>(r->measures.size()));
        for (const double value : r->measures) put(out, value);
    }
    return out;
}

std::vector<std::optional<CaseResult>> decode_rows(const std::string& bytes) {
    Reader in(bytes);
    std::vector<std::optional<CaseResult>> rows(in.get<std::uint64_t>());
    for (std::optional<CaseResult>& row : rows) {
        if (in.get<std::uint8_t>() == 0) continue;
        CaseResult r;
        r.index = static_cast<std::size_t>(in.get<std::uint64_t>());
        r.status = static_cast<model::CaseStatus>(in.get<std::int32_t>());
        r.wall_time = in.get<double>();
        r.steps = in.get<std::int64_t>();
        r.message = in.get_string(static_cast<std::size_t>(in.get<std::uint64_t>()));
        visit_metrics(r.metrics,
                      [&](const MetricInfo&, double& value) { value = in.get<double>(); });
        r.measures.resize(static_cast<std::size_t>(in.get<std::uint64_t>()));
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
