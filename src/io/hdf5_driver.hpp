#pragma once
// The HDF5 file driver of the files wakesweep writes (private to io): POSIX I/O like HDF5's
// sec2 driver, with one difference. A failed write (ENOSPC, EDQUOT, EFBIG, EIO, ...) is not
// reported to HDF5: the driver records the first error (file, errno, offset) and discards
// that and every later write of the file, so that HDF5's own state stays sound and the file
// closes cleanly; hdf5::File checks the record after every flush and close and throws.
//
// Why: HDF5 1.10 does not survive a failed H5Fclose (the file stays registered half
// destroyed; a second close, or H5_term_library at exit, uses freed memory: the exit-139 crash
// of a full disk). A file with a recorded error is never renamed into place (its writer
// removes it), so the discarded bytes are never read.

#include <hdf5.h>

#include <memory>
#include <mutex>
#include <string>

namespace wakesweep::io::hdf5::detail {

// The write record of one file, shared by the driver and the File that opened it.
struct WriteState {
    std::mutex mutex;
    std::string error; // one line, empty while every write succeeded
};

// A file access property list for `state` (the driver registered on first use).
hid_t recording_fapl(const std::shared_ptr<WriteState>& state);

} // namespace wakesweep::io::hdf5::detail
