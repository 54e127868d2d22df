#pragma once
// A thin RAII layer over the HDF5 1.10 C API and its H5DS (dimension scale) library: only what
// the case files and the study index need. Handles are move-only and close themselves; every
// failing HDF5 call throws std::runtime_error naming the call, the file/object path and the
// innermost message of the HDF5 error stack (HDF5's own printing of that stack is switched off,
// per thread, since a thread-safe HDF5 keeps one error stack per thread).
//
// Files are laid out so that netCDF-4 readers (netCDF-C, netCDF4-python, h5netcdf, xarray) take
// them as netCDF-4: link and attribute creation order tracked and indexed on the file, every
// group and every dataset; text attributes as scalar fixed-length strings (netCDF's NC_CHAR);
// dimensions as H5DS dimension scales (see create_netcdf_dimension for dimensions that have no
// coordinate variable).

#include <hdf5.h>

#include <concepts>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <utility>
#include <vector>

namespace wakesweep::io::hdf5 {

namespace detail {
struct WriteState;
}

// Element types a dataset may hold.
template <class T>
concept Element = std::same_as<T, double> || std::same_as<T, std::int64_t>;

// Owns one HDF5 identifier and closes it with the matching H5?close. Move-only.
class Handle {
  public:
    using Closer = herr_t (*)(hid_t);
    Handle() = default;
    Handle(hid_t id, Closer closer) noexcept : m_id(id), m_closer(closer) {}
    Handle(Handle&& other) noexcept
        : m_id(std::exchange(other.m_id, H5I_INVALID_HID)), m_closer(other.m_closer) {}
    Handle& operator=(Handle&& other) noexcept;
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }

    hid_t id() const noexcept { return m_id; }
    bool valid() const noexcept { return m_id >= 0; }
    // Closes now; throws if HDF5 reports an error (the destructor swallows it instead).
    void close(const std::string& what = "identifier");
    void reset() noexcept;

  private:
    hid_t m_id = H5I_INVALID_HID;
    Closer m_closer = nullptr;
};

class PropList : public Handle {
  public:
    PropList() = default;
    // Takes ownership of a property list identifier.
    explicit PropList(hid_t id) noexcept : Handle(id, H5Pclose) {}
    // H5Pcreate(cls), e.g. H5P_DATASET_CREATE.
    static PropList create(hid_t cls);
};

class DataSpace : public Handle {
  public:
    DataSpace() = default;
    // Takes ownership of a dataspace identifier.
    explicit DataSpace(hid_t id) noexcept : Handle(id, H5Sclose) {}
    static DataSpace scalar();
    // 1-D space of `size` elements growing up to `max_size` (H5S_UNLIMITED for no bound).
    static DataSpace simple(hsize_t size, hsize_t max_size);
    static DataSpace simple(hsize_t size) { return simple(size, size); }
    // Current number of elements (1 for a scalar space).
    hsize_t size() const;
};

// The class of an attribute's stored type, enough to read it back generically.
enum class AttributeClass { string, floating, integer, other };

// Attributes of a file (its root group), a group or a dataset. All scalar.
class AttributeHolder : public Handle {
  public:
    AttributeHolder() = default;
    // Writes (or replaces) a scalar attribute.
    void set_attribute(const std::string& name, const std::string& value) const;
    void set_attribute(const std::string& name, const char* value) const {
        set_attribute(name, std::string(value));
    }
    void set_attribute(const std::string& name, double value) const;
    void set_attribute(const std::string& name, std::int64_t value) const;

    bool has_attribute(const std::string& name) const;
    // Names in creation order.
    std::vector<std::string> attribute_names() const;
    AttributeClass attribute_class(const std::string& name) const;
    // Fixed- or variable-length string; trailing NULs dropped.
    std::string string_attribute(const std::string& name) const;
    // Any integer or floating attribute, converted.
    double double_attribute(const std::string& name) const;
    std::int64_t int64_attribute(const std::string& name) const;

    // Object path for messages ("file.h5:/wake/x").
    const std::string& path() const noexcept { return m_path; }
    // Closes now, naming the object if HDF5 fails (closing a file writes it out).
    void close() { Handle::close(m_path); }

  protected:
    AttributeHolder(hid_t id, Closer closer, std::string path) noexcept
        : Handle(id, closer), m_path(std::move(path)) {}
    std::string m_path;
};

class DataSet : public AttributeHolder {
  public:
    DataSet() = default;
    // Current number of elements (1-D datasets).
    hsize_t size() const;
    // Grows an extendible dataset to `size` elements (no data written).
    void set_extent(hsize_t size) const;
    // Appends at the end of a 1-D extendible dataset: one H5Dset_extent and one H5Dwrite.
    template <Element T>
    void append(std::span<const T> values) const;
    // Writes the whole dataset (its size must be values.size()).
    template <Element T>
    void write(std::span<const T> values) const;
    template <Element T>
    std::vector<T> read() const;

    // Dimension scales (H5DS): make this dataset a scale called `dimension_name`, attach a scale
    // to dimension `index` of this dataset.
    void make_scale(const std::string& dimension_name) const;
    void attach_scale(const DataSet& scale, unsigned index = 0) const;
    bool is_scale() const;
    bool is_attached(const DataSet& scale, unsigned index = 0) const;

  private:
    friend class Location;
    DataSet(hid_t id, std::string path) noexcept;
};

// Datasets of 1-D chunked storage, every chunk with a Fletcher-32 checksum (H5Pset_fletcher32):
// a read of a chunk whose bytes changed fails ("data error detected by Fletcher32 checksum").
struct ChunkedOptions {
    hsize_t chunk = 4096;     // elements per chunk [-]
    bool extendible = true;   // unlimited maximum size (H5S_UNLIMITED)
    hsize_t initial_size = 0; // elements at creation [-]
};

class Group;

// A file's root group or any group: attributes, children groups and datasets.
class Location : public AttributeHolder {
  public:
    Location() = default;
    Group create_group(const std::string& name) const;
    Group open_group(const std::string& name) const;
    bool has_link(const std::string& name) const;

    // 1-D chunked dataset of T (extendible by default), attribute creation order tracked.
    template <Element T>
    DataSet create_chunked(const std::string& name, const ChunkedOptions& options) const;
    // 1-D dataset of T with the given values: one chunk with a Fletcher-32 checksum (contiguous
    // when empty: a chunk cannot be larger than a fixed-size dataset).
    template <Element T>
    DataSet create_fixed(const std::string& name, std::span<const T> values) const;
    DataSet open_dataset(const std::string& name) const;

  protected:
    using AttributeHolder::AttributeHolder;
    // Creates a dataset of any file type (used for netCDF dimension datasets).
    DataSet create_dataset(const std::string& name, hid_t file_type, const DataSpace& space,
                           const PropList& dcpl) const;
    friend DataSet create_netcdf_dimension(const Location& where, const std::string& name,
                                           hsize_t length, bool unlimited);
};

class Group : public Location {
  public:
    Group() = default;

  private:
    friend class Location;
    Group(hid_t id, std::string path) noexcept;
};

class File : public Location {
  public:
    File() = default;
    // Creates (truncating) a file for writing, creation order tracked and indexed. Its writes
    // go through a driver that records the first write error (hdf5_driver.hpp) instead of
    // failing HDF5: flush() and close() throw it, one line naming the file and the errno.
    static File create(const std::string& filename);
    static File open_read_only(const std::string& filename);
    // True when `filename` exists and carries the HDF5 signature (never throws).
    static bool is_hdf5(const std::string& filename) noexcept;
    void flush() const;
    // Closes now; throws if HDF5 or the file system (a recorded write error) failed.
    void close();
    // The first write error of a created file ("cannot write ... (errno 28, ENOSPC)"), or "".
    std::string write_error() const;
    const std::string& filename() const noexcept { return m_filename; }

  private:
    File(hid_t id, std::string filename) noexcept;
    std::string m_filename;
    std::shared_ptr<detail::WriteState> m_state; // created files only
};

// Reads every dataset of the file in full and every attribute (so that every chunk's checksum
// is checked); returns the first error, one line, or "" when the file reads back whole.
std::string read_everything(const std::string& filename) noexcept;

// Throws std::invalid_argument unless `text` is valid UTF-8 without NUL (the position of the
// first bad byte is named). `what` says whose text it is.
void check_text(const std::string& text, const std::string& what);

// netCDF-4 marks a dimension that has no coordinate variable with a dimension-scale dataset of
// that name whose NAME attribute is this prefix followed by the length printed as "%10d"
// (netCDF-C libhdf5/nc4hdf.c, nc4_create_dim_wo_var); readers hide the dataset from variables.
inline constexpr const char* k_netcdf_dimension_without_variable =
    "This is a netCDF dimension but not a netCDF variable.";

// Creates such a dimension (a 32-bit float dataset never written, as netCDF-C does) of `length`
// elements, unlimited (chunk 1) when asked.
DataSet create_netcdf_dimension(const Location& where, const std::string& name, hsize_t length,
                                bool unlimited);
// Grows the dimension dataset to `length` and rewrites the length in its NAME attribute.
void set_netcdf_dimension_length(const DataSet& dimension, hsize_t length);

// Switches off HDF5's automatic printing of its error stack for the calling thread (idempotent;
// every function here calls it first).
void silence_errors() noexcept;

} // namespace wakesweep::io::hdf5
