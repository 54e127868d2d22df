#include "wakesweep/io/output_dir.hpp"

#include "errno_text.hpp"

#include <fmt/format.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <system_error>

namespace wakesweep::io {

namespace fs = std::filesystem;

OutputLock::OutputLock(OutputLock&& other) noexcept
    : m_fd(std::exchange(other.m_fd, -1)), m_shard_fd(std::exchange(other.m_shard_fd, -1)),
      m_warning(std::move(other.m_warning)) {}

OutputLock& OutputLock::operator=(OutputLock&& other) noexcept {
    if (this != &other) {
        this->~OutputLock();
        m_fd = std::exchange(other.m_fd, -1);
        m_shard_fd = std::exchange(other.m_shard_fd, -1);
        m_warning = std::move(other.m_warning);
    }
    return *this;
}

OutputLock::~OutputLock() {
    // Closing the descriptor releases the flock (the lock file itself stays: removing it
    // would let a third run lock a new file while a second still waits on the old one).
    if (m_shard_fd >= 0) ::close(std::exchange(m_shard_fd, -1));
    if (m_fd >= 0) ::close(std::exchange(m_fd, -1));
}

namespace {

std::string host_name() {
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0) return "?";
    return host;
}

// What the holder wrote into its lock file ("pid 123 on node7"), or empty.
std::string holder_of(const fs::path& file) {
    std::ifstream in(file);
    std::string line;
    std::getline(in, line);
    return line;
}

bool unsupported(int error) {
    return error == ENOLCK || error == EOPNOTSUPP || error == ENOSYS || error == EINVAL;
}

enum class Taken { yes, busy, unsupported, failed };

// flock(fd, how | LOCK_NB), retried on EINTR.
Taken take(int fd, int how, int& error) {
    while (::flock(fd, how | LOCK_NB) != 0) {
        error = errno;
        if (error == EINTR) continue;
        if (error == EWOULDBLOCK) return Taken::busy;
        return unsupported(error) ? Taken::unsupported : Taken::failed;
    }
    return Taken::yes;
}

// The holder's line: truncated and rewritten by whoever holds the lock exclusively.
void sign(int fd) {
    const std::string line =
        fmt::format("pid {} on {}\n", static_cast<long>(::getpid()), host_name());
    if (::ftruncate(fd, 0) == 0) {
        const ssize_t ignored = ::pwrite(fd, line.data(), line.size(), 0);
        (void)ignored; // the line is for messages only
    }
}

} // namespace

LockResult lock_output_dir(const std::string& dir, std::size_t shard_index,
                           std::size_t shard_count) {
    LockResult result;
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
        result.error = fmt::format("cannot create the output directory {}: {}", dir,
                                   detail::errno_text(ec.value()));
        return result;
    }
    const bool sharded = shard_count > 1;
    const fs::path main_file = fs::path(dir) / ".wakesweep.lock";
    const fs::path shard_file =
        fs::path(dir) / fmt::format(".wakesweep.shard-{}-of-{}.lock", shard_index, shard_count);
    const auto open_lock = [&](const fs::path& file, int& error) {
        const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
        if (fd < 0) error = errno;
        return fd;
    };
    int error = 0;
    const int fd = open_lock(main_file, error);
    if (fd < 0) {
        result.error = fmt::format("cannot open the lock file {}: {}", main_file.string(),
                                   detail::errno_text(error));
        return result;
    }
    const auto busy_message = [&](const fs::path& file, const char* what) {
        const std::string holder = holder_of(file);
        return fmt::format("{} is in use by another `wakesweep run`{} ({} is locked{}); wait "
                           "for it to end or write into another directory",
                           dir, what, file.string(), holder.empty() ? "" : " by " + holder);
    };
    switch (take(fd, sharded ? LOCK_SH : LOCK_EX, error)) {
    case Taken::yes:
        break;
    case Taken::busy: {
        // Held shared (by shards) or exclusively (by an unsharded run, which signed the file)?
        const bool by_shards = !sharded && take(fd, LOCK_SH, error) == Taken::yes;
        ::close(fd);
        result.busy = true;
        result.error =
            by_shards ? fmt::format("{} is in use by `wakesweep run --shard` runs ({} is locked "
                                    "shared); wait for them to end or write into another "
                                    "directory",
                                    dir, main_file.string())
                      : busy_message(main_file, sharded ? " (not a shard)" : "");
        return result;
    }
    case Taken::unsupported:
        ::close(fd);
        result.lock = OutputLock(-1, -1,
                                 fmt::format("the file system of {} does not support flock ({}): "
                                             "running without a lock; do not start "
                                             "another run on this directory meanwhile",
                                             dir, detail::errno_text(error)));
        return result;
    case Taken::failed:
        ::close(fd);
        result.error =
            fmt::format("cannot lock {}: {}", main_file.string(), detail::errno_text(error));
        return result;
    }
    if (!sharded) {
        sign(fd);
        result.lock = OutputLock(fd, -1, "");
        return result;
    }
    const int shard_fd = open_lock(shard_file, error);
    if (shard_fd < 0) {
        ::close(fd);
        result.error = fmt::format("cannot open the lock file {}: {}", shard_file.string(),
                                   detail::errno_text(error));
        return result;
    }
    switch (take(shard_fd, LOCK_EX, error)) {
    case Taken::yes:
        sign(shard_fd);
        result.lock = OutputLock(fd, shard_fd, "");
        return result;
    case Taken::busy:
        result.busy = true;
        result.error = busy_message(shard_file, " of the same shard");
        break;
    case Taken::unsupported:
    case Taken::failed:
        result.error =
            fmt::format("cannot lock {}: {}", shard_file.string(), detail::errno_text(error));
        break;
    }
    ::close(shard_fd);
    ::close(fd);
    return result;
}

namespace {

// The text without its comment lines (the header names the input file and the version) and,
// when `with_base` is false, without the base block (top-level key `base:` to the next
// top-level key): another version may write the base with other keys (new defaults).
std::string identity(const std::string& text, bool with_base) {
    std::istringstream in(text);
    std::string out;
    bool in_base = false;
    for (std::string line; std::getline(in, line);) {
        if (line.starts_with("#")) continue;
        if (!line.empty() && line.front() != ' ') in_base = line.starts_with("base:");
        if (!in_base || with_base) out += line + "\n";
    }
    return out;
}

// "0.4.0" of "# Resolved study, written by wakesweep 0.4.0 from s.yaml: ...", or "".
std::string writer_version(const std::string& text) {
    const std::string tag = "written by wakesweep ";
    const std::size_t at = text.find(tag);
    if (at == std::string::npos) return {};
    const std::size_t begin = at + tag.size();
    return text.substr(begin, text.find(' ', begin) - begin);
}

} // namespace

std::optional<std::string> other_study_in(const std::string& dir,
                                          const std::string& resolved_yaml) {
    const fs::path file = fs::path(dir) / "study.resolved.yaml";
    std::error_code ec;
    if (!fs::exists(file, ec)) return std::nullopt;
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in && !in.eof())
        return fmt::format("cannot read {} to check which study the directory holds",
                           file.string());
    const bool same_version = writer_version(text.str()) == writer_version(resolved_yaml);
    if (identity(text.str(), same_version) == identity(resolved_yaml, same_version))
        return std::nullopt;
    return fmt::format("{} holds another study ({} differs from this study's resolved form); "
                       "use another directory, or --force to replace it and run every case",
                       dir, file.string());
}

void write_file_atomically(const std::string& path, const std::string& text) {
    const std::string part =
        fmt::format("{}.{}.{}.part", path, host_name(), static_cast<long>(::getpid()));
    const auto fail = [&](int error, const std::string& what) {
        ::unlink(part.c_str()); // no .part left behind, not even an empty one
        throw std::runtime_error(what + ": " + detail::errno_text(error));
    };
    const int fd = ::open(part.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) fail(errno, "cannot create " + part);
    std::size_t done = 0;
    while (done < text.size()) {
        const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) {
            const int error = errno;
            ::close(fd);
            fail(error, "cannot write " + part);
        }
        done += static_cast<std::size_t>(n);
    }
    if (::close(fd) != 0) fail(errno, "cannot write " + part);
    if (::rename(part.c_str(), path.c_str()) != 0) fail(errno, "cannot rename " + part);
}

} // namespace wakesweep::io
