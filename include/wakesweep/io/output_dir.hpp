#pragma once
// The output directory of `wakesweep run`: its lock and its study (docs/study-file.md,
// "The output directory").
//
// Lock: an advisory flock(2) on DIR/.wakesweep.lock, taken by the MPI root only (the ranks of
// one job share it: they are one run). An unsharded run takes it exclusively; a run of shard
// i/N takes it shared and DIR/.wakesweep.shard-i-of-N.lock exclusively, so shards run at once
// but never the same shard twice, nor a shard beside an unsharded run. flock works across the
// nodes of NFS (Linux emulates it with POSIX locks since 2.6.12) and Lustre (mounted with
// -o flock); where the file system refuses (ENOLCK, EOPNOTSUPP, ENOSYS) the run goes on
// without a lock and says so on stderr.
//
// Study: the resolved study is DIR/study.resolved.yaml (never the input file). A DIR whose
// study.resolved.yaml holds another study (its text without comment lines differs) is refused
// unless forced.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>

namespace wakesweep::io {

class OutputLock {
  public:
    OutputLock() = default;
    OutputLock(int fd, int shard_fd, std::string warning) noexcept
        : m_fd(fd), m_shard_fd(shard_fd), m_warning(std::move(warning)) {}
    OutputLock(OutputLock&& other) noexcept;
    OutputLock& operator=(OutputLock&& other) noexcept;
    OutputLock(const OutputLock&) = delete;
    OutputLock& operator=(const OutputLock&) = delete;
    ~OutputLock(); // releases (closes the lock files)

    bool held() const noexcept { return m_fd >= 0; }
    // Why no lock is held although asked for (unsupported file system), or empty.
    const std::string& warning() const noexcept { return m_warning; }

  private:
    int m_fd = -1;       // DIR/.wakesweep.lock
    int m_shard_fd = -1; // DIR/.wakesweep.shard-i-of-N.lock
    std::string m_warning;
};

struct LockResult {
    OutputLock lock;   // held, or not held with a warning (flock unsupported)
    bool busy = false; // another run holds it: do not run
    std::string error; // busy or failed: one line saying why (who holds it, when known)
};

// Creates DIR if needed and locks it (shard_count <= 1: unsharded). Never throws.
LockResult lock_output_dir(const std::string& dir, std::size_t shard_index,
                           std::size_t shard_count);

// The study of DIR (its study.resolved.yaml) compared with `resolved_yaml`: nullopt when DIR
// has none or the same study, else a one-line reason. Comment lines are ignored (the header
// names the input file, which may be given by another path); a file written by another
// wakesweep version is compared without its base block (which lists every key of that
// version's schema with its default): name, seed, description, sweep and flutter blocks.
std::optional<std::string> other_study_in(const std::string& dir, const std::string& resolved_yaml);

// Writes `text` to `path` through a unique .part and a rename; removes the .part and throws
// std::system_error (naming the file and errno) when it cannot.
void write_file_atomically(const std::string& path, const std::string& text);

} // namespace wakesweep::io
