#include "wakesweep/study/study_runner.hpp"

#include <algorithm>
#include <charconv>
#include <chrono>
#include <cmath>
#include <limits>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <string>

namespace wakesweep::study {

namespace {

std::size_t parse_count(std::string_view text, std::string_view whole) {
    std::size_t value = 0;
    const char* end = text.data() + text.size();
    const auto [ptr, ec] = std::from_chars(text.data(), end, value);
    if (text.empty() || ec != std::errc() || ptr != end)
        throw std::invalid_argument("shard '" + std::string(whole) +
                                    "' is not of the form i/N (e.g. 3/8)");
    return value;
}

} // namespace

Shard parse_shard(std::string_view text) {
    const std::size_t slash = text.find('/');
    if (slash == std::string_view::npos)
        throw std::invalid_argument("shard '" + std::string(text) +
                                    "' is not of the form i/N (e.g. 3/8)");
    Shard shard;
    shard.index = parse_count(text.substr(0, slash), text);
    shard.count = parse_count(text.substr(slash + 1), text);
    if (shard.count < 1 || shard.index < 1 || shard.index > shard.count)
        throw std::invalid_argument("shard '" + std::string(text) +
                                    "' needs 1 <= i <= N (shards are numbered from 1)");
    return shard;
}

std::vector<std::size_t> shard_cases(std::span<const double> cost, Shard shard) {
    std::vector<std::size_t> all(cost.size());
    std::iota(all.begin(), all.end(), std::size_t{0});
    if (shard.count <= 1) return all;
    std::vector<double> load(shard.count, 0.0);
    std::vector<std::size_t> mine;
    for (const std::size_t i : longest_first(all, cost)) {
        const auto least = static_cast<std::size_t>(std::min_element(load.begin(), load.end()) -
                                                    load.begin()); // first minimum
        load[least] += cost[i];
        if (least + 1 == shard.index) mine.push_back(i);
    }
    std::sort(mine.begin(), mine.end());
    return mine;
}

bool needs_run(const std::optional<CaseResult>& stored, RunPolicy policy) {
    if (!stored || policy.force) return true;
    switch (stored->status) {
    case model::CaseStatus::completed:
    case model::CaseStatus::diverged:
        return false;
    case model::CaseStatus::failed:
        return policy.retry_failed;
    case model::CaseStatus::interrupted:
        return true;
    }
    return true;
}

StudyRunReport run_study(std::span<const double> cost, const CaseStore& store,
                         const StudyRunOptions& options, MpiFarm* farm) {
    const std::size_t n = cost.size();
    StudyRunReport report;
    report.root = farm == nullptr || farm->root();
    StudyProgress& c = report.counts;
    const std::vector<std::size_t> members = shard_cases(cost, options.shard);
    std::vector<char> in_shard(n, 0);
    for (const std::size_t i : members) in_shard[i] = 1;

    std::vector<std::size_t> order;
    double total_cost = 0.0;
    if (report.root) {
        report.rows.resize(n);
        std::vector<std::size_t> to_run;
        for (std::size_t i = 0; i < n; ++i) {
            report.rows[i] = store.stored(i);
            if (in_shard[i] != 0 && needs_run(report.rows[i], options.policy)) {
                to_run.push_back(i);
                total_cost += cost[i];
            }
        }
        order = longest_first(to_run, cost);
        c.cases = n;
        c.in_shard = members.size();
        c.to_run = to_run.size();
        c.skipped = members.size() - to_run.size();
    }

    const auto t0 = std::chrono::steady_clock::now();
    double done_cost = 0.0;
    const auto refresh = [&] {
        c.elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        c.eta = done_cost > 0.0 ? c.elapsed * std::max(total_cost - done_cost, 0.0) / done_cost
                                : std::numeric_limits<double>::quiet_NaN();
        if (c.done == c.to_run) c.eta = 0.0;
    };
    const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
        std::chrono::duration<double>(std::max(options.progress_interval, 0.05)));
    auto next_report = t0 + interval; // no report before anything could have happened

    ExecutionHooks hooks;
    hooks.stop = options.stop;
    hooks.tick_interval = std::min(options.progress_interval, 0.25);
    hooks.started = [&](std::size_t) { ++c.running; };
    hooks.returned = [&](std::size_t) { --c.running; };
    hooks.finished = [&](CaseResult&& r) {
        --c.running;
        switch (r.status) {
        case model::CaseStatus::completed:
            ++c.completed;
            break;
        case model::CaseStatus::diverged:
            ++c.diverged;
            break;
        case model::CaseStatus::failed:
            ++c.failed;
            break;
        case model::CaseStatus::interrupted:
            ++c.interrupted;
            break;
        }
        if (is_final(r.status)) {
            ++c.done;
            done_cost += cost[r.index];
        }
        if (r.index < report.rows.size()) report.rows[r.index] = std::move(r);
    };
    hooks.tick = [&] {
        if (!options.progress || c.to_run == 0 || std::chrono::steady_clock::now() < next_report)
            return;
        refresh();
        options.progress(c);
        next_report = std::chrono::steady_clock::now() + interval;
    };

    if (farm != nullptr && farm->size() > 1) {
        farm->run(order, options.jobs, store.run, hooks);
    } else {
        WorkQueue queue(order);
        run_thread_pool(queue, plan_threads(options.jobs, order.size()), store.run, hooks);
    }

    std::string verdict;
    if (report.root) {
        for (std::size_t i = 0; i < n; ++i)
            if (in_shard[i] == 0) report.rows[i] = store.stored(i); // other shards' progress
        for (const std::size_t i : members) {
            const std::optional<CaseResult>& row = report.rows[i];
            if (!row || !is_final(row->status))
                ++report.unfinished;
            else if (row->status == model::CaseStatus::failed)
                ++report.failed;
        }
        report.interrupted = report.unfinished > 0;
        refresh();
        c.final = true;
        if (options.progress) options.progress(c);
        verdict = std::to_string(report.failed) + " " + std::to_string(report.unfinished);
    }
    if (farm != nullptr && farm->size() > 1) {
        std::istringstream in(farm->broadcast(verdict));
        in >> report.failed >> report.unfinished;
        report.interrupted = report.unfinished > 0;
    }
    return report;
}

} // namespace wakesweep::study
