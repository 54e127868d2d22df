#pragma once
// One case file: streams the time histories and wake snapshots of a simulation into a
// netCDF-4-compatible HDF5 file (layout in docs/case-file.md), written as `<path>.part` and
// renamed to `<path>` only by finish(). A file at `<path>` is therefore always complete; a
// `.part` is never to be trusted (abort() and the destructor remove it).

#include "wakesweep/model/checkpoint.hpp"
#include "wakesweep/model/observer.hpp"

#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <variant>
#include <vector>

namespace wakesweep::io {

// The case file could not be written (a full disk, a quota, an I/O error): one line naming the
// file and the errno. Thrown by CaseWriter from history(), wake(), finish() and its
// constructor; the writer has then removed its .part.
class WriteError : public std::runtime_error {
  public:
    using std::runtime_error::runtime_error;
};

// A root attribute value: a number (stored as a 64-bit float) or a text.
using AttributeValue = std::variant<double, std::string>;

// What finish() stores besides the outcome.
struct CaseMetadata {
    std::string wakesweep_version; // version of the writing program; empty = library_version()
    std::string config;            // the resolved case YAML
    // Extra root attributes in this order, e.g. {"case_id", "c0042"}, {"case_hash", "9f2c..."},
    // {"linear.flutter_speed", 31.2}.
    std::vector<std::pair<std::string, AttributeValue>> attributes;
    // Case parameters by dotted key ("section.sigma" -> "0.1"), stored as attributes of group
    // `parameters`: as a double when the whole text parses as a number, else as text.
    std::vector<std::pair<std::string, std::string>> parameters;
};

struct CaseWriterOptions {
    std::size_t history_chunk = 4096;  // rows per chunk (and per write) of the histories [-]
    std::size_t snapshot_chunk = 1024; // snapshots per chunk of wake/time, wake/count [-]
    std::size_t vortex_chunk = 16384;  // vortices per chunk of wake/x, z, gamma [-]
    bool durable = true;               // fsync the file before the rename in finish()
};

class CaseWriter final : public model::Observer {
  public:
    // Creates (truncating) `<path>.part` and writes its skeleton at once, so that a full disk
    // stops a case before it runs. Throws WriteError when it cannot.
    explicit CaseWriter(std::string path, CaseWriterOptions options = {});
    // Without a successful finish(): closes and removes the .part (never throws).
    ~CaseWriter() override;
    CaseWriter(const CaseWriter&) = delete;
    CaseWriter& operator=(const CaseWriter&) = delete;

    // Buffered; HDF5 is written, and the file flushed (H5Fflush), once every history_chunk rows
    // (or snapshot_chunk snapshots, vortex_chunk vortices). A failed write throws WriteError
    // and aborts the writer (the .part is removed; later calls throw the same error).
    void history(const model::HistorySample& sample) override;
    // x, z and gamma must have one length (std::invalid_argument otherwise).
    void wake(const model::WakeSnapshot& snapshot) override;

    // The state to store as group `checkpoint` (docs/case-file.md), written last by finish().
    // Without it (a simulation that failed before its first step) the file has no such group.
    void set_checkpoint(const model::Checkpoint& checkpoint);

    // Writes the buffers and the attributes, closes the file and renames `<path>.part` to
    // `<path>` (replacing an older `<path>`). On failure throws and removes the .part.
    void finish(const model::CaseOutcome& outcome, const CaseMetadata& metadata);
    // Closes and removes the .part; the writer takes no more data (never throws).
    void abort() noexcept;

    const std::string& path() const noexcept { return m_path; }
    std::string part_path() const { return m_path + ".part"; }
    std::int64_t history_rows() const noexcept { return m_history_rows; }
    std::int64_t snapshots() const noexcept { return m_snapshots; }

  private:
    struct Impl;
    std::string m_path;
    std::int64_t m_history_rows = 0;
    std::int64_t m_snapshots = 0;
    std::unique_ptr<Impl> m_impl; // null once finished or aborted
    std::string m_error;          // the write error that aborted the writer, if any
    [[noreturn]] void failed(const std::exception& e);
};

// What a study's resume needs to know about an existing case file.
struct CaseFileInfo {
    bool ok = false;     // the file opens as HDF5 and carries a `status` attribute
    std::string status;  // completed | diverged | failed | interrupted
    std::string message; // the outcome's message
    std::map<std::string, std::string> strings; // every text root attribute
    std::map<std::string, double> numbers;      // every numeric root attribute
    std::string error;                          // why ok is false
};

// Never throws: a missing, truncated, non-HDF5 or unfinished file gives ok = false.
CaseFileInfo read_case_info(const std::string& path) noexcept;

} // namespace wakesweep::io
