#include "wakesweep/study/scheduler.hpp"

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <exception>
#include <numeric>
#include <thread>

namespace wakesweep::study {

bool is_final(model::CaseStatus status) {
    return status != model::CaseStatus::interrupted;
}

std::optional<model::CaseStatus> parse_status(std::string_view text) {
    for (const model::CaseStatus s : {model::CaseStatus::completed, model::CaseStatus::diverged,
                                      model::CaseStatus::failed, model::CaseStatus::interrupted})
        if (text == model::to_string(s)) return s;
    return std::nullopt;
}

std::optional<std::size_t> WorkQueue::pop() {
    const std::lock_guard lock(m_mutex);
    if (m_closed || m_next >= m_order.size()) return std::nullopt;
    return m_order[m_next++];
}

std::vector<std::size_t> WorkQueue::pop(std::size_t n) {
    const std::lock_guard lock(m_mutex);
    std::vector<std::size_t> out;
    while (!m_closed && m_next < m_order.size() && out.size() < n) out.push_back(m_order[m_next++]);
    return out;
}

void WorkQueue::close() {
    const std::lock_guard lock(m_mutex);
    m_closed = true;
}

bool WorkQueue::closed() const {
    const std::lock_guard lock(m_mutex);
    return m_closed;
}

std::size_t WorkQueue::remaining() const {
    const std::lock_guard lock(m_mutex);
    return m_closed ? 0 : m_order.size() - m_next;
}

std::vector<std::size_t> longest_first(std::span<const std::size_t> cases,
                                       std::span<const double> cost) {
    std::vector<std::size_t> out(cases.begin(), cases.end());
    std::stable_sort(out.begin(), out.end(), [&](std::size_t a, std::size_t b) {
        if (cost[a] != cost[b]) return cost[a] > cost[b];
        return a < b;
    });
    return out;
}

ThreadPlan plan_threads(int jobs, std::size_t cases, int ranks) {
    jobs = std::max(jobs, 1);
    ranks = std::max(ranks, 1);
    const std::size_t per_rank =
        (cases + static_cast<std::size_t>(ranks) - 1) / static_cast<std::size_t>(ranks);
    ThreadPlan plan;
    plan.pool =
        static_cast<int>(std::clamp<std::size_t>(per_rank, 1, static_cast<std::size_t>(jobs)));
    plan.kernel_threads = std::max(1, jobs / plan.pool);
    return plan;
}

CaseResult run_guarded(const CaseRunner& run, std::size_t index, int kernel_threads,
                       const std::atomic<bool>& stop) {
    try {
        CaseResult r = run(index, kernel_threads, stop);
        r.index = index;
        return r;
    } catch (const std::exception& e) {
        CaseResult r;
        r.index = index;
        r.status = model::CaseStatus::failed;
        r.message = e.what();
        return r;
    } catch (...) {
        CaseResult r;
        r.index = index;
        r.status = model::CaseStatus::failed;
        r.message = "unknown exception";
        return r;
    }
}

ExecutionSummary run_thread_pool(WorkQueue& queue, ThreadPlan plan, const CaseRunner& run,
                                 const ExecutionHooks& hooks) {
    std::atomic<bool> halt{false};
    std::atomic<bool> saw_interrupted{false};
    std::mutex hook_mutex;
    std::mutex state_mutex;
    std::condition_variable wake;
    int active = std::max(plan.pool, 1);
    std::size_t finished = 0;

    const auto worker = [&] {
        while (!halt.load()) {
            const std::optional<std::size_t> index = queue.pop();
            if (!index) break;
            {
                const std::lock_guard lock(hook_mutex);
                if (hooks.started) hooks.started(*index);
            }
            CaseResult r = run_guarded(run, *index, plan.kernel_threads, halt);
            if (r.status == model::CaseStatus::interrupted) saw_interrupted = true;
            {
                const std::lock_guard lock(hook_mutex);
                ++finished;
                if (hooks.finished) hooks.finished(std::move(r));
            }
        }
        {
            const std::lock_guard lock(state_mutex);
            --active;
        }
        wake.notify_all();
    };

    std::vector<std::thread> threads;
    const int n = active;
    threads.reserve(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) threads.emplace_back(worker);

    const auto interval = std::chrono::duration<double>(std::max(hooks.tick_interval, 0.01));
    const auto poll = std::chrono::milliseconds(20); // stop latency
    auto next_tick = std::chrono::steady_clock::now();
    std::unique_lock lock(state_mutex);
    while (active > 0) {
        wake.wait_for(lock, poll);
        lock.unlock();
        if (hooks.stop != nullptr && hooks.stop->load() && !halt.load()) {
            halt = true;
            queue.close();
        }
        if (hooks.tick && std::chrono::steady_clock::now() >= next_tick) {
            const std::lock_guard hook_lock(hook_mutex);
            hooks.tick();
            next_tick = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(interval);
        }
        lock.lock();
    }
    lock.unlock();
    for (std::thread& t : threads) t.join();

    ExecutionSummary summary;
    summary.interrupted =
        halt.load() || saw_interrupted.load() || (hooks.stop != nullptr && hooks.stop->load());
    summary.finished = finished;
    return summary;
}

} // namespace wakesweep::study
