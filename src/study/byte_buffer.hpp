#pragma once
// Flat byte buffers of trivially copyable fields, the format of the MPI farm's messages
// (mpi_farm.cpp) and of the rows run_adaptive broadcasts (adaptive_study.cpp): the ranks are
// one build on one kind of node, so fields go as their bytes. Private to study.

#include "wakesweep/study/metrics.hpp"
#include "wakesweep/study/scheduler.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace wakesweep::study::detail {

class ByteWriter {
  public:
    template <class T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        m_bytes.append(reinterpret_cast<const char*>(&value), sizeof(T));
    }
    // Its length (uint64), then its bytes.
    void put_string(const std::string& s) {
        put(static_cast<std::uint64_t>(s.size()));
        m_bytes.append(s);
    }
    // A row without its measures: index, status, wall time, steps, message, the metrics in
    // visit_metrics order.
    void put_result(const CaseResult& r) {
        put(static_cast<std::uint64_t>(r.index));
        put(static_cast<std::int32_t>(r.status));
        put(r.wall_time);
        put(r.steps);
        put_string(r.message);
        visit_metrics(r.metrics, [&](const MetricInfo&, double value) { put(value); });
    }
    const std::string& bytes() const noexcept { return m_bytes; }
    std::string take() noexcept { return std::move(m_bytes); }

  private:
    std::string m_bytes;
};

// Reads what ByteWriter wrote; bytes that run short throw std::runtime_error("<what>: ..."),
// never read past the end.
class ByteReader {
  public:
    ByteReader(const std::string& bytes, const char* what) : m_bytes(bytes), m_what(what) {}
    template <class T>
    T get() {
        static_assert(std::is_trivially_copyable_v<T>);
        need(sizeof(T), "a field");
        T value;
        std::memcpy(&value, m_bytes.data() + m_pos, sizeof(T));
        m_pos += sizeof(T);
        return value;
    }
    std::string get_string() {
        const std::size_t n = get_count(1, "a text");
        std::string s = m_bytes.substr(m_pos, n);
        m_pos += n;
        return s;
    }
    // A uint64 count of items that take at least `item_bytes` each: checked against the bytes
    // left before anything is sized by it (a truncated or corrupt count throws instead of
    // allocating or reading out of bounds).
    std::size_t get_count(std::size_t item_bytes, const char* items) {
        const auto n = get<std::uint64_t>();
        if (item_bytes > 0 && n > remaining() / item_bytes)
            throw std::runtime_error(std::string(m_what) + ": a count of " + std::to_string(n) +
                                     " " + items + " runs past the " + std::to_string(remaining()) +
                                     " bytes left");
        return static_cast<std::size_t>(n);
    }
    CaseResult get_result() {
        CaseResult r;
        r.index = static_cast<std::size_t>(get<std::uint64_t>());
        r.status = static_cast<model::CaseStatus>(get<std::int32_t>());
        r.wall_time = get<double>();
        r.steps = get<std::int64_t>();
        r.message = get_string();
        visit_metrics(r.metrics, [&](const MetricInfo&, double& value) { value = get<double>(); });
        return r;
    }
    std::size_t remaining() const noexcept { return m_bytes.size() - m_pos; }
    bool at_end() const noexcept { return m_pos == m_bytes.size(); }

  private:
    void need(std::size_t n, const char* item) const {
        if (n > remaining())
            throw std::runtime_error(std::string(m_what) + ": truncated bytes (" + item + " of " +
                                     std::to_string(n) + " bytes, " + std::to_string(remaining()) +
                                     " left)");
    }
    const std::string& m_bytes;
    const char* m_what;
    std::size_t m_pos = 0;
};

} // namespace wakesweep::study::detail
