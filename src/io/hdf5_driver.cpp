#include "hdf5_driver.hpp"

#include "errno_text.hpp"

#include <fmt/format.h>

#include <H5FDpublic.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <new>
#include <stdexcept>

namespace wakesweep::io::hdf5::detail {

namespace {

// What H5Pset_driver copies into a property list: the record to write into.
struct DriverInfo {
    std::shared_ptr<WriteState> state;
};

struct DriverFile {
    H5FD_t pub; // first member: HDF5 sees a DriverFile* as an H5FD_t*
    int fd = -1;
    haddr_t eoa = 0;
    haddr_t eof = 0;
    dev_t device = 0;
    ino_t inode = 0;
    std::string name;
    std::shared_ptr<WriteState> state;
    bool discarding = false; // an error was recorded: later writes are dropped
};

DriverFile* as_file(H5FD_t* f) {
    return reinterpret_cast<DriverFile*>(f);
}
const DriverFile* as_file(const H5FD_t* f) {
    return reinterpret_cast<const DriverFile*>(f);
}

// sec2's limit: the largest offset an off_t can address.
constexpr haddr_t k_max_address = (static_cast<haddr_t>(1) << (8 * sizeof(off_t) - 1)) - 1;

void* info_copy(const void* info) {
    return new (std::nothrow) DriverInfo(*static_cast<const DriverInfo*>(info));
}
herr_t info_free(void* info) {
    delete static_cast<DriverInfo*>(info);
    return 0;
}

H5FD_t* open_file(const char* name, unsigned flags, hid_t fapl, haddr_t maxaddr) {
    if (name == nullptr || *name == '\0' || maxaddr == 0 || maxaddr > k_max_address) return nullptr;
    int o = (flags & H5F_ACC_RDWR) != 0 ? O_RDWR : O_RDONLY;
    if ((flags & H5F_ACC_TRUNC) != 0) o |= O_TRUNC;
    if ((flags & H5F_ACC_CREAT) != 0) o |= O_CREAT;
    if ((flags & H5F_ACC_EXCL) != 0) o |= O_EXCL;
    const int fd = ::open(name, o | O_CLOEXEC, 0666);
    if (fd < 0) return nullptr;
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        ::close(fd);
        return nullptr;
    }
    auto* file = new (std::nothrow) DriverFile;
    if (file == nullptr) {
        ::close(fd);
        return nullptr;
    }
    std::memset(&file->pub, 0, sizeof file->pub);
    file->fd = fd;
    file->eof = static_cast<haddr_t>(st.st_size);
    file->device = st.st_dev;
    file->inode = st.st_ino;
    file->name = name;
    if (const auto* info = static_cast<const DriverInfo*>(H5Pget_driver_info(fapl)))
        file->state = info->state;
    return &file->pub;
}

herr_t close_file(H5FD_t* f) {
    DriverFile* file = as_file(f);
    const int result = ::close(file->fd);
    delete file;
    return result == 0 ? 0 : -1;
}

int compare(const H5FD_t* a, const H5FD_t* b) {
    const DriverFile* x = as_file(a);
    const DriverFile* y = as_file(b);
    if (x->device != y->device) return x->device < y->device ? -1 : 1;
    if (x->inode != y->inode) return x->inode < y->inode ? -1 : 1;
    return 0;
}

herr_t query(const H5FD_t*, unsigned long* flags) {
    // sec2's features, so that HDF5 lays files out as it does with the default driver.
    if (flags != nullptr)
        *flags = H5FD_FEAT_AGGREGATE_METADATA | H5FD_FEAT_ACCUMULATE_METADATA |
                 H5FD_FEAT_DATA_SIEVE | H5FD_FEAT_AGGREGATE_SMALLDATA |
                 H5FD_FEAT_POSIX_COMPAT_HANDLE | H5FD_FEAT_DEFAULT_VFD_COMPATIBLE;
    return 0;
}

haddr_t get_eoa(const H5FD_t* f, H5FD_mem_t) {
    return as_file(f)->eoa;
}
herr_t set_eoa(H5FD_t* f, H5FD_mem_t, haddr_t addr) {
    as_file(f)->eoa = addr;
    return 0;
}
haddr_t get_eof(const H5FD_t* f, H5FD_mem_t) {
    return as_file(f)->eof;
}
herr_t get_handle(H5FD_t* f, hid_t, void** handle) {
    *handle = &as_file(f)->fd;
    return 0;
}

herr_t read_file(H5FD_t* f, H5FD_mem_t, hid_t, haddr_t addr, size_t size, void* buffer) {
    DriverFile* file = as_file(f);
    auto* out = static_cast<unsigned char*>(buffer);
    while (size > 0) {
        const ssize_t n = ::pread(file->fd, out, size, static_cast<off_t>(addr));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) return -1;
        if (n == 0) { // past the end of the file: zeros, as sec2
            std::memset(out, 0, size);
            break;
        }
        out += n, addr += static_cast<haddr_t>(n), size -= static_cast<size_t>(n);
    }
    return 0;
}

void record(DriverFile* file, const std::string& what, int error) {
    file->discarding = true;
    if (!file->state) return;
    const std::lock_guard<std::mutex> lock(file->state->mutex);
    if (file->state->error.empty())
        file->state->error =
            fmt::format("cannot {} '{}': {}", what, file->name, io::detail::errno_text(error));
}

herr_t write_file(H5FD_t* f, H5FD_mem_t, hid_t, haddr_t addr, size_t size, const void* buffer) {
    DriverFile* file = as_file(f);
    const haddr_t end = addr + size;
    if (!file->discarding) {
        const auto* in = static_cast<const unsigned char*>(buffer);
        while (size > 0) {
            const ssize_t n = ::pwrite(file->fd, in, size, static_cast<off_t>(addr));
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) {
                record(file, fmt::format("write {} bytes at offset {} to", size, addr),
                       n < 0 ? errno : EIO);
                break;
            }
            in += n, addr += static_cast<haddr_t>(n), size -= static_cast<size_t>(n);
        }
    }
    if (end > file->eof) file->eof = end;
    return 0; // never a failure: see hdf5_driver.hpp
}

herr_t truncate_file(H5FD_t* f, hid_t, hbool_t) {
    DriverFile* file = as_file(f);
    if (file->eoa == file->eof) return 0;
    if (!file->discarding && ::ftruncate(file->fd, static_cast<off_t>(file->eoa)) != 0)
        record(file, "truncate", errno);
    file->eof = file->eoa;
    return 0;
}

herr_t lock_file(H5FD_t* f, hbool_t rw) {
    // As sec2: a non-blocking flock, ignored where the file system has none.
    if (::flock(as_file(f)->fd, (rw ? LOCK_EX : LOCK_SH) | LOCK_NB) == 0 || errno == ENOSYS)
        return 0;
    return -1;
}
herr_t unlock_file(H5FD_t* f) {
    if (::flock(as_file(f)->fd, LOCK_UN) == 0 || errno == ENOSYS) return 0;
    return -1;
}

hid_t driver_id() {
    static const hid_t id = [] {
        static H5FD_class_t cls;
        std::memset(&cls, 0, sizeof cls);
        cls.name = "wakesweep_recording";
        cls.maxaddr = k_max_address;
        cls.fc_degree = H5F_CLOSE_WEAK;
        cls.fapl_size = sizeof(DriverInfo);
        cls.fapl_copy = info_copy;
        cls.fapl_free = info_free;
        cls.open = open_file;
        cls.close = close_file;
        cls.cmp = compare;
        cls.query = query;
        cls.get_eoa = get_eoa;
        cls.set_eoa = set_eoa;
        cls.get_eof = get_eof;
        cls.get_handle = get_handle;
        cls.read = read_file;
        cls.write = write_file;
        cls.truncate = truncate_file;
        cls.lock = lock_file;
        cls.unlock = unlock_file;
        const H5FD_mem_t map[H5FD_MEM_NTYPES] = H5FD_FLMAP_DICHOTOMY;
        std::memcpy(cls.fl_map, map, sizeof map);
        return H5FDregister(&cls);
    }();
    return id;
}

} // namespace

hid_t recording_fapl(const std::shared_ptr<WriteState>& state) {
    const hid_t id = driver_id();
    if (id < 0) throw std::runtime_error("cannot register the HDF5 file driver");
    const hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    if (fapl < 0) throw std::runtime_error("HDF5 H5Pcreate failed (file access)");
    const DriverInfo info{state};
    if (H5Pset_driver(fapl, id, &info) < 0) {
        H5Pclose(fapl);
        throw std::runtime_error("HDF5 H5Pset_driver failed");
    }
    return fapl;
}

} // namespace wakesweep::io::hdf5::detail
