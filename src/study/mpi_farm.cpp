// The MPI master-worker farm (protocol in mpi_farm.hpp). The only file that sees <mpi.h>.
#include "wakesweep/study/mpi_farm.hpp"

#include "byte_buffer.hpp"

// The C API only: without these, Open MPI's and MPICH's mpi.h pull in the deprecated C++
// bindings, which need libmpi_cxx (only MPI::MPI_C is linked).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <mutex>
#include <stdexcept>
#include <thread>

namespace wakesweep::study {

namespace {

enum Tag : int { k_tag_request = 4101, k_tag_assign = 4102, k_tag_interrupt = 4103 };
enum class RequestKind : std::uint8_t { request = 0, bye = 1 };

void check(int rc, const char* call) {
    if (rc != MPI_SUCCESS) {
        char text[MPI_MAX_ERROR_STRING];
        int length = 0;
        MPI_Error_string(rc, text, &length);
        throw std::runtime_error(std::string(call) +
                                 " failed: " + std::string(text, static_cast<std::size_t>(length)));
    }
}

// Messages are flat byte buffers (byte_buffer.hpp).
using Packer = detail::ByteWriter;

class Unpacker : public detail::ByteReader {
  public:
    explicit Unpacker(const std::string& bytes) : ByteReader(bytes, "MPI farm message") {}
};

void send(const std::string& bytes, int destination, int tag) {
    check(MPI_Send(bytes.data(), static_cast<int>(bytes.size()), MPI_BYTE, destination, tag,
                   MPI_COMM_WORLD),
          "MPI_Send");
}

// Receives the message that a probe found (source and tag from the status).
std::string receive(const MPI_Status& probed) {
    int count = 0;
    check(MPI_Get_count(&probed, MPI_BYTE, &count), "MPI_Get_count");
    std::string bytes(static_cast<std::size_t>(count), '\0');
    check(MPI_Recv(bytes.data(), count, MPI_BYTE, probed.MPI_SOURCE, probed.MPI_TAG, MPI_COMM_WORLD,
                   MPI_STATUS_IGNORE),
          "MPI_Recv");
    return bytes;
}

std::string receive_blocking(int source, int tag) {
    MPI_Status status;
    check(MPI_Probe(source, tag, MPI_COMM_WORLD, &status), "MPI_Probe");
    return receive(status);
}

bool probe(int source, int tag, MPI_Status& status) {
    int flag = 0;
    check(MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &status), "MPI_Iprobe");
    return flag != 0;
}

// The threads of one rank: cases are fed by the rank's main thread (the only one calling MPI),
// results are collected for it.
class LocalPool {
  public:
    LocalPool(ThreadPlan plan, const CaseRunner& run)
        : m_slots(static_cast<std::size_t>(std::max(plan.pool, 1))),
          m_kernel_threads(plan.kernel_threads), m_run(run) {
        for (std::size_t i = 0; i < m_slots; ++i) m_workers.emplace_back([this] { loop(); });
    }
    ~LocalPool() {
        {
            const std::lock_guard lock(m_mutex);
            m_finish = true;
        }
        m_work.notify_all();
        for (std::thread& t : m_workers) t.join();
    }
    LocalPool(const LocalPool&) = delete;
    LocalPool& operator=(const LocalPool&) = delete;

    std::size_t free_slots() const {
        const std::lock_guard lock(m_mutex);
        const std::size_t busy = m_pending.size() + m_running;
        return busy >= m_slots ? 0 : m_slots - busy;
    }
    void feed(const std::vector<std::size_t>& indices) {
        if (indices.empty()) return;
        {
            const std::lock_guard lock(m_mutex);
            m_pending.insert(m_pending.end(), indices.begin(), indices.end());
        }
        m_work.notify_all();
    }
    std::vector<std::size_t> drop_pending() {
        const std::lock_guard lock(m_mutex);
        std::vector<std::size_t> out(m_pending.begin(), m_pending.end());
        m_pending.clear();
        return out;
    }
    void halt() { m_halt = true; }
    bool idle() const {
        const std::lock_guard lock(m_mutex);
        return m_pending.empty() && m_running == 0 && m_results.empty();
    }
    std::vector<CaseResult> take_results() {
        const std::lock_guard lock(m_mutex);
        std::vector<CaseResult> out;
        out.swap(m_results);
        return out;
    }
    void wait_for_result(std::chrono::milliseconds timeout) {
        std::unique_lock lock(m_mutex);
        m_done.wait_for(lock, timeout, [this] { return !m_results.empty(); });
    }

  private:
    void loop() {
        std::unique_lock lock(m_mutex);
        while (true) {
            m_work.wait(lock, [this] { return !m_pending.empty() || m_finish; });
            if (m_pending.empty()) return;
            const std::size_t index = m_pending.front();
            m_pending.pop_front();
            ++m_running;
            lock.unlock();
            CaseResult r = run_guarded(m_run, index, m_kernel_threads, m_halt);
            lock.lock();
            m_results.push_back(std::move(r));
            --m_running;
            m_done.notify_all();
        }
    }

    const std::size_t m_slots;
    const int m_kernel_threads;
    const CaseRunner& m_run;
    mutable std::mutex m_mutex;
    std::condition_variable m_work;
    std::condition_variable m_done;
    std::deque<std::size_t> m_pending;
    std::size_t m_running = 0;
    std::vector<CaseResult> m_results;
    bool m_finish = false;
    std::atomic<bool> m_halt{false};
    std::vector<std::thread> m_workers;
};

bool stop_requested(const ExecutionHooks& hooks) {
    return hooks.stop != nullptr && hooks.stop->load();
}

ExecutionSummary run_root(int size, WorkQueue& queue, ThreadPlan plan, const CaseRunner& run,
                          const ExecutionHooks& hooks) {
    ExecutionSummary summary;
    LocalPool pool(plan, run);
    std::vector<bool> active(static_cast<std::size_t>(size), true);
    active[0] = false;
    int remote = size - 1;
    bool stopping = false;
    bool saw_interrupted = false;
    const auto interval = std::chrono::duration<double>(std::max(hooks.tick_interval, 0.01));
    auto next_tick = std::chrono::steady_clock::now();

    const auto finished = [&](CaseResult&& r) {
        if (r.status == model::CaseStatus::interrupted) saw_interrupted = true;
        ++summary.finished;
        if (hooks.finished) hooks.finished(std::move(r));
    };
    const auto started = [&](const std::vector<std::size_t>& indices) {
        if (hooks.started)
            for (const std::size_t i : indices) hooks.started(i);
    };
    const auto returned = [&](std::size_t index) {
        if (hooks.returned) hooks.returned(index);
    };

    // Stop handing out, stop the local cases and tell every worker still there.
    const auto stop_if_asked = [&] {
        if (stopping || !(stop_requested(hooks) || saw_interrupted)) return;
        stopping = true;
        queue.close();
        pool.halt();
        for (const std::size_t i : pool.drop_pending()) returned(i);
        for (int w = 1; w < size; ++w)
            if (active[static_cast<std::size_t>(w)]) send(std::string(), w, k_tag_interrupt);
    };

    while (true) {
        bool busy = false;
        stop_if_asked();

        MPI_Status status;
        while (probe(MPI_ANY_SOURCE, k_tag_request, status)) {
            busy = true;
            const int source = status.MPI_SOURCE;
            const std::string message = receive(status);
            Unpacker in(message);
            const auto kind = static_cast<RequestKind>(in.get<std::uint8_t>());
            const auto free_slots = static_cast<std::size_t>(in.get<std::uint32_t>());
            const auto n_results = in.get<std::uint32_t>();
            for (std::uint32_t i = 0; i < n_results; ++i) finished(in.get_result());
            const auto n_returned = in.get<std::uint32_t>();
            for (std::uint32_t i = 0; i < n_returned; ++i)
                returned(static_cast<std::size_t>(in.get<std::uint64_t>()));
            if (kind == RequestKind::bye) {
                active[static_cast<std::size_t>(source)] = false;
                --remote;
                continue;
            }
            stop_if_asked(); // an interrupted row stops the study before this answer
            const std::vector<std::size_t> assigned =
                stopping ? std::vector<std::size_t>{} : queue.pop(free_slots);
            started(assigned);
            Packer out;
            out.put(static_cast<std::uint8_t>(stopping || queue.remaining() == 0));
            out.put(static_cast<std::uint8_t>(stopping));
            out.put(static_cast<std::uint32_t>(assigned.size()));
            for (const std::size_t i : assigned) out.put(static_cast<std::uint64_t>(i));
            send(out.bytes(), source, k_tag_assign);
        }

        if (!stopping) {
            const std::size_t free_slots = pool.free_slots();
            if (free_slots > 0) {
                const std::vector<std::size_t> assigned = queue.pop(free_slots);
                started(assigned);
                pool.feed(assigned);
            }
        }
        const bool idle = pool.idle(); // before taking results: idle then means all are taken
        for (CaseResult& r : pool.take_results()) {
            busy = true;
            finished(std::move(r));
        }
        if (hooks.tick && std::chrono::steady_clock::now() >= next_tick) {
            hooks.tick();
            next_tick = std::chrono::steady_clock::now() +
                        std::chrono::duration_cast<std::chrono::steady_clock::duration>(interval);
        }
        if (remote == 0 && idle && (stopping || queue.remaining() == 0)) break;
        if (!busy) pool.wait_for_result(std::chrono::milliseconds(2));
    }
    summary.interrupted = stopping || saw_interrupted;
    return summary;
}

ExecutionSummary run_worker(ThreadPlan plan, const CaseRunner& run, const ExecutionHooks& hooks) {
    ExecutionSummary summary;
    LocalPool pool(plan, run);
    bool exhausted = false;
    bool interrupted = false;
    bool halted = false;
    std::vector<CaseResult> unsent;
    std::vector<std::size_t> handed_back;

    const auto message = [&](RequestKind kind, std::size_t free_slots) {
        Packer out;
        out.put(static_cast<std::uint8_t>(kind));
        out.put(static_cast<std::uint32_t>(free_slots));
        out.put(static_cast<std::uint32_t>(unsent.size()));
        for (const CaseResult& r : unsent) out.put_result(r);
        out.put(static_cast<std::uint32_t>(handed_back.size()));
        for (const std::size_t i : handed_back) out.put(static_cast<std::uint64_t>(i));
        summary.finished += unsent.size();
        unsent.clear();
        handed_back.clear();
        return out.bytes();
    };

    while (true) {
        MPI_Status status;
        if (probe(0, k_tag_interrupt, status)) {
            receive(status);
            interrupted = true;
        }
        if (stop_requested(hooks)) interrupted = true;
        if (interrupted && !halted) {
            halted = true;
            pool.halt();
            const std::vector<std::size_t> dropped = pool.drop_pending();
            handed_back.insert(handed_back.end(), dropped.begin(), dropped.end());
        }
        const bool idle = pool.idle();
        for (CaseResult& r : pool.take_results()) {
            if (r.status == model::CaseStatus::interrupted) summary.interrupted = true;
            unsent.push_back(std::move(r));
        }
        if ((exhausted || interrupted) && idle) {
            send(message(RequestKind::bye, 0), 0, k_tag_request);
            break;
        }
        const std::size_t free_slots = exhausted || interrupted ? 0 : pool.free_slots();
        if (free_slots > 0 || !unsent.empty() || !handed_back.empty()) {
            send(message(RequestKind::request, free_slots), 0, k_tag_request);
            const std::string reply = receive_blocking(0, k_tag_assign);
            Unpacker in(reply);
            if (in.get<std::uint8_t>() != 0) exhausted = true;
            if (in.get<std::uint8_t>() != 0) interrupted = true;
            const auto n = in.get<std::uint32_t>();
            std::vector<std::size_t> assigned;
            for (std::uint32_t i = 0; i < n; ++i)
                assigned.push_back(static_cast<std::size_t>(in.get<std::uint64_t>()));
            if (interrupted)
                handed_back.insert(handed_back.end(), assigned.begin(), assigned.end());
            else
                pool.feed(assigned);
            continue;
        }
        pool.wait_for_result(std::chrono::milliseconds(5));
    }
    summary.interrupted = summary.interrupted || interrupted;
    return summary;
}

} // namespace

bool mpi_compiled() noexcept {
    return true;
}

MpiFarm::MpiFarm() {
    int initialized = 0;
    check(MPI_Initialized(&initialized), "MPI_Initialized");
    if (initialized == 0) {
        int provided = 0;
        check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided), "MPI_Init_thread");
    }
    check(MPI_Comm_rank(MPI_COMM_WORLD, &m_rank), "MPI_Comm_rank");
    check(MPI_Comm_size(MPI_COMM_WORLD, &m_size), "MPI_Comm_size");
    MPI_Comm node;
    check(MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, m_rank, MPI_INFO_NULL, &node),
          "MPI_Comm_split_type");
    check(MPI_Comm_size(node, &m_local_size), "MPI_Comm_size");
    MPI_Comm_free(&node);
}

MpiFarm::~MpiFarm() {
    int finalized = 0;
    MPI_Finalized(&finalized);
    if (finalized == 0) MPI_Finalize();
}

ExecutionSummary MpiFarm::run(const std::vector<std::size_t>& order, int jobs,
                              const CaseRunner& run, const ExecutionHooks& hooks) {
    // Everyone learns the order's length (for the thread plan); only the root hands it out.
    std::uint64_t n = root() ? order.size() : 0;
    check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
    const ThreadPlan plan = plan_threads(jobs, static_cast<std::size_t>(n), m_size);
    ExecutionSummary summary;
    if (root()) {
        WorkQueue queue(order);
        summary = run_root(m_size, queue, plan, run, hooks);
    } else {
        summary = run_worker(plan, run, hooks);
    }
    check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
    return summary;
}

std::string MpiFarm::broadcast(const std::string& text_on_root) const {
    std::uint64_t n = root() ? text_on_root.size() : 0;
    check(MPI_Bcast(&n, 1, MPI_UINT64_T, 0, MPI_COMM_WORLD), "MPI_Bcast");
    std::string text = root() ? text_on_root : std::string(static_cast<std::size_t>(n), '\0');
    if (n > 0)
        check(MPI_Bcast(text.data(), static_cast<int>(n), MPI_BYTE, 0, MPI_COMM_WORLD),
              "MPI_Bcast");
    return text;
}

void MpiFarm::abort(int code) const {
    MPI_Abort(MPI_COMM_WORLD, code);
    std::_Exit(code);
}

} // namespace wakesweep::study
