#include "wakesweep/io/hdf5.hpp"

#include "errno_text.hpp"
#include "hdf5_driver.hpp"
#include "utf8.hpp"

#include <H5DSpublic.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <system_error>

namespace wakesweep::io::hdf5 {

void silence_errors() noexcept {
    // A thread-safe HDF5 keeps the automatic error handler per thread.
    thread_local bool silenced = false;
    if (!silenced) {
        H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
        silenced = true;
    }
}

namespace {

struct StackText {
    std::string innermost; // "H5F__super_read: truncated file"
    int error = 0;         // an "errno = N" found in any entry (a driver's I/O error)
};

// One line: HDF5's driver messages carry a ctime() text, which ends with a newline.
std::string one_line(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

herr_t walk_error(unsigned /*n*/, const H5E_error2_t* error, void* client) {
    auto* text = static_cast<StackText*>(client);
    const std::string desc = error->desc ? error->desc : "";
    text->innermost = std::string(error->func_name ? error->func_name : "?") + ": " + desc;
    if (const std::size_t at = desc.find("errno = "); at != std::string::npos) {
        text->error = std::atoi(desc.c_str() + at + 8);
        // "file read failed: time = ..., filename = ..., errno = 5, ...": keep the first words
        text->innermost = std::string(error->func_name ? error->func_name : "?") + ": " +
                          desc.substr(0, desc.find(':'));
    }
    return 0;
}

[[noreturn]] void fail(const char* call, const std::string& path) {
    StackText stack;
    H5Ewalk2(H5E_DEFAULT, H5E_WALK_DOWNWARD, walk_error, &stack);
    H5Eclear2(H5E_DEFAULT);
    std::string message = std::string("HDF5 ") + call + " failed on '" + path + "'";
    if (!stack.innermost.empty()) message += " (" + stack.innermost;
    if (stack.error != 0) message += ": " + io::detail::errno_text(stack.error);
    if (!stack.innermost.empty()) message += ")";
    throw std::runtime_error(one_line(message));
}

template <class R>
R check(R result, const char* call, const std::string& path) {
    if (result < 0) fail(call, path);
    return result;
}

template <Element T>
hid_t memory_type() {
    if constexpr (std::same_as<T, double>)
        return H5T_NATIVE_DOUBLE;
    else
        return H5T_NATIVE_INT64;
}

// Little-endian IEEE / two's complement in the file whatever the machine.
template <Element T>
hid_t file_type() {
    if constexpr (std::same_as<T, double>)
        return H5T_IEEE_F64LE;
    else
        return H5T_STD_I64LE;
}

Handle attribute_handle(hid_t id) {
    return Handle(id, H5Aclose);
}
Handle type_handle(hid_t id) {
    return Handle(id, H5Tclose);
}

// Creation order tracked and indexed: netCDF-4 numbers variables, dimensions and attributes by
// it, and netCDF-C refuses to modify files without it.
constexpr unsigned k_order = H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED;

PropList dataset_creation(const std::string& path) {
    PropList dcpl = PropList::create(H5P_DATASET_CREATE);
    // (Fletcher-32 goes with a chunk: the callers that chunk add it.)
    check(H5Pset_attr_creation_order(dcpl.id(), k_order), "H5Pset_attr_creation_order", path);
    // No modification times: the same case gives the same bytes.
    check(H5Pset_obj_track_times(dcpl.id(), false), "H5Pset_obj_track_times", path);
    return dcpl;
}

std::string child_path(const std::string& parent, const std::string& name) {
    // Paths read "file.h5:/group/name"; the root's own path is "file.h5:/".
    if (!parent.empty() && parent.back() == '/') return parent + name;
    return parent + "/" + name;
}

} // namespace

// --- Handle ---------------------------------------------------------------------------------

Handle& Handle::operator=(Handle&& other) noexcept {
    if (this != &other) {
        reset();
        m_id = std::exchange(other.m_id, H5I_INVALID_HID);
        m_closer = other.m_closer;
    }
    return *this;
}

void Handle::close(const std::string& what) {
    if (!valid()) return;
    silence_errors();
    const hid_t id = std::exchange(m_id, H5I_INVALID_HID);
    if (m_closer != nullptr && m_closer(id) < 0) fail("close", what);
}

void Handle::reset() noexcept {
    if (!valid()) return;
    const hid_t id = std::exchange(m_id, H5I_INVALID_HID);
    silence_errors();
    if (m_closer != nullptr && m_closer(id) < 0) H5Eclear2(H5E_DEFAULT);
}

// --- PropList, DataSpace --------------------------------------------------------------------

PropList PropList::create(hid_t cls) {
    silence_errors();
    return PropList(check(H5Pcreate(cls), "H5Pcreate", "property list"));
}

DataSpace DataSpace::scalar() {
    silence_errors();
    return DataSpace(check(H5Screate(H5S_SCALAR), "H5Screate", "dataspace"));
}

DataSpace DataSpace::simple(hsize_t size, hsize_t max_size) {
    silence_errors();
    return DataSpace(check(H5Screate_simple(1, &size, &max_size), "H5Screate_simple", "dataspace"));
}

hsize_t DataSpace::size() const {
    silence_errors();
    return static_cast<hsize_t>(
        check(H5Sget_simple_extent_npoints(id()), "H5Sget_simple_extent_npoints", "dataspace"));
}

// --- attributes -----------------------------------------------------------------------------

void AttributeHolder::set_attribute(const std::string& name, const std::string& value) const {
    silence_errors();
    check_text(name, "the name of an attribute of '" + m_path + "'");
    const std::string where = m_path + "@" + name;
    check_text(value, "attribute '" + where + "'");
    if (has_attribute(name)) check(H5Adelete(id(), name.c_str()), "H5Adelete", where);
    // netCDF's NC_CHAR: scalar fixed-length string of the text's length, NUL-terminated pad.
    // HDF5 has no zero-size string type: an empty text is stored as one NUL (readers strip it).
    const size_t size = value.empty() ? 1 : value.size();
    Handle type = type_handle(check(H5Tcopy(H5T_C_S1), "H5Tcopy", where));
    check(H5Tset_size(type.id(), size), "H5Tset_size", where);
    check(H5Tset_strpad(type.id(), H5T_STR_NULLTERM), "H5Tset_strpad", where);
    bool ascii = true;
    for (const char c : value) ascii = ascii && static_cast<unsigned char>(c) < 0x80;
    check(H5Tset_cset(type.id(), ascii ? H5T_CSET_ASCII : H5T_CSET_UTF8), "H5Tset_cset", where);
    const DataSpace space = DataSpace::scalar();
    Handle attribute = attribute_handle(
        check(H5Acreate2(id(), name.c_str(), type.id(), space.id(), H5P_DEFAULT, H5P_DEFAULT),
              "H5Acreate2", where));
    const std::string buffer = value.empty() ? std::string(1, '\0') : value;
    check(H5Awrite(attribute.id(), type.id(), buffer.data()), "H5Awrite", where);
}

namespace {

void write_numeric_attribute(hid_t owner, const std::string& name, hid_t file_type_id,
                             hid_t memory_type_id, const void* value, const std::string& where,
                             bool exists) {
    if (exists) check(H5Adelete(owner, name.c_str()), "H5Adelete", where);
    const DataSpace space = DataSpace::scalar();
    Handle attribute = attribute_handle(
        check(H5Acreate2(owner, name.c_str(), file_type_id, space.id(), H5P_DEFAULT, H5P_DEFAULT),
              "H5Acreate2", where));
    check(H5Awrite(attribute.id(), memory_type_id, value), "H5Awrite", where);
}

} // namespace

void AttributeHolder::set_attribute(const std::string& name, double value) const {
    silence_errors();
    check_text(name, "the name of an attribute of '" + m_path + "'");
    write_numeric_attribute(id(), name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &value,
                            m_path + "@" + name, has_attribute(name));
}

void AttributeHolder::set_attribute(const std::string& name, std::int64_t value) const {
    silence_errors();
    check_text(name, "the name of an attribute of '" + m_path + "'");
    write_numeric_attribute(id(), name, H5T_STD_I64LE, H5T_NATIVE_INT64, &value,
                            m_path + "@" + name, has_attribute(name));
}

bool AttributeHolder::has_attribute(const std::string& name) const {
    silence_errors();
    return check(H5Aexists(id(), name.c_str()), "H5Aexists", m_path + "@" + name) > 0;
}

namespace {

herr_t collect_name(hid_t /*location*/, const char* name, const H5A_info_t* /*info*/,
                    void* client) {
    static_cast<std::vector<std::string>*>(client)->emplace_back(name);
    return 0;
}

} // namespace

std::vector<std::string> AttributeHolder::attribute_names() const {
    silence_errors();
    std::vector<std::string> names;
    hsize_t index = 0;
    if (H5Aiterate2(id(), H5_INDEX_CRT_ORDER, H5_ITER_INC, &index, collect_name, &names) < 0) {
        // Objects written without creation-order tracking: fall back to name order.
        H5Eclear2(H5E_DEFAULT);
        names.clear();
        index = 0;
        check(H5Aiterate2(id(), H5_INDEX_NAME, H5_ITER_INC, &index, collect_name, &names),
              "H5Aiterate2", m_path);
    }
    return names;
}

AttributeClass AttributeHolder::attribute_class(const std::string& name) const {
    silence_errors();
    const std::string where = m_path + "@" + name;
    Handle attribute =
        attribute_handle(check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "H5Aopen", where));
    Handle type = type_handle(check(H5Aget_type(attribute.id()), "H5Aget_type", where));
    switch (check(H5Tget_class(type.id()), "H5Tget_class", where)) {
    case H5T_STRING:
        return AttributeClass::string;
    case H5T_FLOAT:
        return AttributeClass::floating;
    case H5T_INTEGER:
        return AttributeClass::integer;
    default:
        return AttributeClass::other;
    }
}

std::string AttributeHolder::string_attribute(const std::string& name) const {
    silence_errors();
    const std::string where = m_path + "@" + name;
    Handle attribute =
        attribute_handle(check(H5Aopen(id(), name.c_str(), H5P_DEFAULT), "H5Aopen", where));
    Handle type = type_handle(check(H5Aget_type(attribute.id()), "H5Aget_type", where));
    if (check(H5Tget_class(type.id()), "H5Tget_class", where) != H5T_STRING)
        throw std::runtime_error("HDF5 attribute '" + where + "' is not a string");
    Handle space(check(H5Aget_space(attribute.id()), "H5Aget_space", where), H5Sclose);
    const hssize_t count =
        check(H5Sget_simple_extent_npoints(space.id()), "H5Sget_simple_extent_npoints", where);
    if (count == 0) return {}; // H5S_NULL: how netCDF-C stores an empty text
    if (count != 1)
        throw std::runtime_error("HDF5 attribute '" + where + "' is not a scalar string");
    std::string value;
    if (check(H5Tis_variable_str(type.id()), "H5Tis_variable_str", where) > 0) {
        Handle memory = type_handle(check(H5Tcopy(H5T_C_S1), "H5Tcopy", where));
        check(H5Tset_size(memory.id(), H5T_VARIABLE), "H5Tset_size", where);
        char* text = nullptr;
        check(H5Aread(attribute.id(), memory.id(), &text), "H5Aread", where);
        if (text != nullptr) {
            value = text;
            H5free_memory(text);
        }
    } else {
        const size_t size = H5Tget_size(type.id());
        Handle memory = type_handle(check(H5Tcopy(H5T_C_S1), "H5Tcopy", where));
        check(H5Tset_size(memory.id(), size), "H5Tset_size", where);
        check(H5Tset_strpad(memory.id(), H5T_STR_NULLPAD), "H5Tset_strpad", where);
        value.assign(size, '\0');
        check(H5Aread(attribute.id(), memory.id(), value.data()), "H5Aread", where);
    }
    while (!value.empty() && value.back() == '\0') value.pop_back();
    return value;
}

namespace {

template <class T>
T read_numeric_attribute(hid_t owner, const std::string& name, hid_t memory_type_id,
                         const std::string& where) {
    Handle attribute =
        attribute_handle(check(H5Aopen(owner, name.c_str(), H5P_DEFAULT), "H5Aopen", where));
    Handle space(check(H5Aget_space(attribute.id()), "H5Aget_space", where), H5Sclose);
    if (check(H5Sget_simple_extent_npoints(space.id()), "H5Sget_simple_extent_npoints", where) != 1)
        throw std::runtime_error("HDF5 attribute '" + where + "' is not a scalar");
    T value{};
    check(H5Aread(attribute.id(), memory_type_id, &value), "H5Aread", where);
    return value;
}

} // namespace

double AttributeHolder::double_attribute(const std::string& name) const {
    silence_errors();
    return read_numeric_attribute<double>(id(), name, H5T_NATIVE_DOUBLE, m_path + "@" + name);
}

std::int64_t AttributeHolder::int64_attribute(const std::string& name) const {
    silence_errors();
    return read_numeric_attribute<std::int64_t>(id(), name, H5T_NATIVE_INT64, m_path + "@" + name);
}

// --- DataSet --------------------------------------------------------------------------------

DataSet::DataSet(hid_t id, std::string path) noexcept
    : AttributeHolder(id, H5Dclose, std::move(path)) {}

hsize_t DataSet::size() const {
    silence_errors();
    const DataSpace space(check(H5Dget_space(id()), "H5Dget_space", m_path));
    return space.size();
}

void DataSet::set_extent(hsize_t size) const {
    silence_errors();
    check(H5Dset_extent(id(), &size), "H5Dset_extent", m_path);
}

template <Element T>
void DataSet::append(std::span<const T> values) const {
    if (values.empty()) return;
    silence_errors();
    const hsize_t start = size();
    const hsize_t count = values.size();
    set_extent(start + count);
    Handle file_space(check(H5Dget_space(id()), "H5Dget_space", m_path), H5Sclose);
    check(H5Sselect_hyperslab(file_space.id(), H5S_SELECT_SET, &start, nullptr, &count, nullptr),
          "H5Sselect_hyperslab", m_path);
    const DataSpace memory_space = DataSpace::simple(count);
    check(H5Dwrite(id(), memory_type<T>(), memory_space.id(), file_space.id(), H5P_DEFAULT,
                   values.data()),
          "H5Dwrite", m_path);
}

template <Element T>
void DataSet::write(std::span<const T> values) const {
    silence_errors();
    if (size() != values.size())
        throw std::runtime_error("HDF5 write of " + std::to_string(values.size()) +
                                 " values into '" + m_path + "' of " + std::to_string(size()));
    if (values.empty()) return;
    check(H5Dwrite(id(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
          "H5Dwrite", m_path);
}

template <Element T>
std::vector<T> DataSet::read() const {
    silence_errors();
    std::vector<T> values(size());
    if (!values.empty())
        check(H5Dread(id(), memory_type<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()),
              "H5Dread", m_path);
    return values;
}

template void DataSet::append<double>(std::span<const double>) const;
template void DataSet::append<std::int64_t>(std::span<const std::int64_t>) const;
template void DataSet::write<double>(std::span<const double>) const;
template void DataSet::write<std::int64_t>(std::span<const std::int64_t>) const;
template std::vector<double> DataSet::read<double>() const;
template std::vector<std::int64_t> DataSet::read<std::int64_t>() const;

void DataSet::make_scale(const std::string& dimension_name) const {
    silence_errors();
    check(H5DSset_scale(id(), dimension_name.c_str()), "H5DSset_scale", m_path);
}

void DataSet::attach_scale(const DataSet& scale, unsigned index) const {
    silence_errors();
    check(H5DSattach_scale(id(), scale.id(), index), "H5DSattach_scale",
          m_path + " <- " + scale.path());
}

bool DataSet::is_scale() const {
    silence_errors();
    return check(H5DSis_scale(id()), "H5DSis_scale", m_path) > 0;
}

bool DataSet::is_attached(const DataSet& scale, unsigned index) const {
    silence_errors();
    return check(H5DSis_attached(id(), scale.id(), index), "H5DSis_attached",
                 m_path + " <- " + scale.path()) > 0;
}

// --- Location, Group, File ------------------------------------------------------------------

Group::Group(hid_t id, std::string path) noexcept : Location(id, H5Gclose, std::move(path)) {}

Group Location::create_group(const std::string& name) const {
    silence_errors();
    const std::string where = child_path(m_path, name);
    PropList gcpl = PropList::create(H5P_GROUP_CREATE);
    check(H5Pset_link_creation_order(gcpl.id(), k_order), "H5Pset_link_creation_order", where);
    check(H5Pset_attr_creation_order(gcpl.id(), k_order), "H5Pset_attr_creation_order", where);
    check(H5Pset_obj_track_times(gcpl.id(), false), "H5Pset_obj_track_times", where);
    return Group(check(H5Gcreate2(id(), name.c_str(), H5P_DEFAULT, gcpl.id(), H5P_DEFAULT),
                       "H5Gcreate2", where),
                 where);
}

Group Location::open_group(const std::string& name) const {
    silence_errors();
    const std::string where = child_path(m_path, name);
    return Group(check(H5Gopen2(id(), name.c_str(), H5P_DEFAULT), "H5Gopen2", where), where);
}

bool Location::has_link(const std::string& name) const {
    silence_errors();
    return check(H5Lexists(id(), name.c_str(), H5P_DEFAULT), "H5Lexists",
                 child_path(m_path, name)) > 0;
}

DataSet Location::create_dataset(const std::string& name, hid_t file_type_id,
                                 const DataSpace& space, const PropList& dcpl) const {
    silence_errors();
    const std::string where = child_path(m_path, name);
    return DataSet(check(H5Dcreate2(id(), name.c_str(), file_type_id, space.id(), H5P_DEFAULT,
                                    dcpl.id(), H5P_DEFAULT),
                         "H5Dcreate2", where),
                   where);
}

template <Element T>
DataSet Location::create_chunked(const std::string& name, const ChunkedOptions& options) const {
    silence_errors();
    const std::string where = child_path(m_path, name);
    if (options.chunk == 0) throw std::runtime_error("HDF5 chunk of 0 elements for " + where);
    PropList dcpl = dataset_creation(where);
    check(H5Pset_chunk(dcpl.id(), 1, &options.chunk), "H5Pset_chunk", where);
    check(H5Pset_fletcher32(dcpl.id()), "H5Pset_fletcher32", where);
    const DataSpace space = DataSpace::simple(
        options.initial_size, options.extendible ? H5S_UNLIMITED : options.initial_size);
    return create_dataset(name, file_type<T>(), space, dcpl);
}

template <Element T>
DataSet Location::create_fixed(const std::string& name, std::span<const T> values) const {
    silence_errors();
    const std::string where = child_path(m_path, name);
    const PropList dcpl = dataset_creation(where);
    if (!values.empty()) {
        const hsize_t chunk = values.size();
        check(H5Pset_chunk(dcpl.id(), 1, &chunk), "H5Pset_chunk", where);
        check(H5Pset_fletcher32(dcpl.id()), "H5Pset_fletcher32", where);
    }
    const DataSpace space = DataSpace::simple(values.size());
    DataSet dataset = create_dataset(name, file_type<T>(), space, dcpl);
    dataset.write(values);
    return dataset;
}

template DataSet Location::create_chunked<double>(const std::string&, const ChunkedOptions&) const;
template DataSet Location::create_chunked<std::int64_t>(const std::string&,
                                                        const ChunkedOptions&) const;
template DataSet Location::create_fixed<double>(const std::string&, std::span<const double>) const;
template DataSet Location::create_fixed<std::int64_t>(const std::string&,
                                                      std::span<const std::int64_t>) const;

DataSet Location::open_dataset(const std::string& name) const {
    silence_errors();
    const std::string where = child_path(m_path, name);
    return DataSet(check(H5Dopen2(id(), name.c_str(), H5P_DEFAULT), "H5Dopen2", where), where);
}

File::File(hid_t id, std::string filename) noexcept
    : Location(id, H5Fclose, filename + ":/"), m_filename(std::move(filename)) {}

File File::create(const std::string& filename) {
    silence_errors();
    PropList fcpl = PropList::create(H5P_FILE_CREATE);
    check(H5Pset_link_creation_order(fcpl.id(), k_order), "H5Pset_link_creation_order", filename);
    check(H5Pset_attr_creation_order(fcpl.id(), k_order), "H5Pset_attr_creation_order", filename);
    auto state = std::make_shared<detail::WriteState>();
    PropList fapl(detail::recording_fapl(state));
    // Objects no newer than HDF5 1.8 can read, as netCDF-C does.
    check(H5Pset_libver_bounds(fapl.id(), H5F_LIBVER_EARLIEST, H5F_LIBVER_V18),
          "H5Pset_libver_bounds", filename);
    File file(check(H5Fcreate(filename.c_str(), H5F_ACC_TRUNC, fcpl.id(), fapl.id()), "H5Fcreate",
                    filename),
              filename);
    file.m_state = std::move(state);
    return file;
}

std::string File::write_error() const {
    if (!m_state) return {};
    const std::lock_guard<std::mutex> lock(m_state->mutex);
    return m_state->error;
}

void File::close() {
    AttributeHolder::close();
    if (const std::string error = write_error(); !error.empty()) throw std::runtime_error(error);
}

File File::open_read_only(const std::string& filename) {
    silence_errors();
    return File(check(H5Fopen(filename.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), "H5Fopen", filename),
                filename);
}

bool File::is_hdf5(const std::string& filename) noexcept {
    silence_errors();
    std::error_code error;
    if (!std::filesystem::is_regular_file(filename, error)) return false;
    const htri_t result = H5Fis_hdf5(filename.c_str());
    if (result < 0) H5Eclear2(H5E_DEFAULT);
    return result > 0;
}

void File::flush() const {
    silence_errors();
    check(H5Fflush(id(), H5F_SCOPE_LOCAL), "H5Fflush", m_filename);
    if (const std::string error = write_error(); !error.empty()) throw std::runtime_error(error);
}

// --- netCDF dimensions without coordinate variable ------------------------------------------

namespace {

std::string netcdf_dimension_name(hsize_t length) {
    char number[32];
    std::snprintf(number, sizeof number, "%10llu", static_cast<unsigned long long>(length));
    return std::string(k_netcdf_dimension_without_variable) + number;
}

} // namespace

DataSet create_netcdf_dimension(const Location& where, const std::string& name, hsize_t length,
                                bool unlimited) {
    silence_errors();
    const std::string path = child_path(where.path(), name);
    PropList dcpl = dataset_creation(path);
    if (unlimited) {
        const hsize_t chunk = 1;
        check(H5Pset_chunk(dcpl.id(), 1, &chunk), "H5Pset_chunk", path);
        check(H5Pset_fletcher32(dcpl.id()), "H5Pset_fletcher32", path);
    }
    const DataSpace space = DataSpace::simple(length, unlimited ? H5S_UNLIMITED : length);
    DataSet dimension = where.create_dataset(name, H5T_IEEE_F32BE, space, dcpl);
    dimension.make_scale(netcdf_dimension_name(length));
    return dimension;
}

void set_netcdf_dimension_length(const DataSet& dimension, hsize_t length) {
    silence_errors();
    if (dimension.size() != length) dimension.set_extent(length);
    const std::string name = netcdf_dimension_name(length);
    const std::string where = dimension.path() + "@NAME";
    // Rewrite in place with the stored type, so the attribute stays what H5DSset_scale made.
    Handle attribute =
        attribute_handle(check(H5Aopen(dimension.id(), "NAME", H5P_DEFAULT), "H5Aopen", where));
    Handle type = type_handle(check(H5Aget_type(attribute.id()), "H5Aget_type", where));
    const size_t size = H5Tget_size(type.id());
    if (H5Tis_variable_str(type.id()) > 0 || size < name.size()) {
        attribute.reset();
        dimension.set_attribute("NAME", name);
        return;
    }
    std::string buffer(size, '\0');
    buffer.replace(0, name.size(), name);
    check(H5Awrite(attribute.id(), type.id(), buffer.data()), "H5Awrite", where);
}

// --- reading back, text checks -------------------------------------------------------------

namespace {

struct Visit {
    std::string filename;
    std::string error;
};

// Reads one dataset in full in its own (native) type; for variable-length data the memory
// HDF5 allocates is given back.
void read_dataset(hid_t dataset, const std::string& where) {
    Handle type(check(H5Dget_type(dataset), "H5Dget_type", where), H5Tclose);
    Handle native(check(H5Tget_native_type(type.id(), H5T_DIR_ASCEND), "H5Tget_native_type", where),
                  H5Tclose);
    Handle space(check(H5Dget_space(dataset), "H5Dget_space", where), H5Sclose);
    const hssize_t count =
        check(H5Sget_simple_extent_npoints(space.id()), "H5Sget_simple_extent_npoints", where);
    if (count <= 0) return;
    const size_t size = H5Tget_size(native.id());
    // A chunk at a time would bound the memory; the files here hold at most some 100 MB.
    std::vector<unsigned char> buffer(static_cast<std::size_t>(count) * size);
    check(H5Dread(dataset, native.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), "H5Dread",
          where);
    if (check(H5Tdetect_class(native.id(), H5T_VLEN), "H5Tdetect_class", where) > 0 ||
        check(H5Tis_variable_str(native.id()), "H5Tis_variable_str", where) > 0)
        check(H5Dvlen_reclaim(native.id(), space.id(), H5P_DEFAULT, buffer.data()),
              "H5Dvlen_reclaim", where);
}

herr_t read_attribute(hid_t owner, const char* name, const H5A_info_t*, void* client) {
    auto* visit = static_cast<Visit*>(client);
    const std::string where = visit->filename + "@" + name;
    Handle attribute(check(H5Aopen(owner, name, H5P_DEFAULT), "H5Aopen", where), H5Aclose);
    Handle type(check(H5Aget_type(attribute.id()), "H5Aget_type", where), H5Tclose);
    Handle native(check(H5Tget_native_type(type.id(), H5T_DIR_ASCEND), "H5Tget_native_type", where),
                  H5Tclose);
    Handle space(check(H5Aget_space(attribute.id()), "H5Aget_space", where), H5Sclose);
    const hssize_t count =
        check(H5Sget_simple_extent_npoints(space.id()), "H5Sget_simple_extent_npoints", where);
    if (count <= 0) return 0;
    std::vector<unsigned char> buffer(static_cast<std::size_t>(count) * H5Tget_size(native.id()));
    check(H5Aread(attribute.id(), native.id(), buffer.data()), "H5Aread", where);
    if (check(H5Tis_variable_str(native.id()), "H5Tis_variable_str", where) > 0 ||
        check(H5Tdetect_class(native.id(), H5T_VLEN), "H5Tdetect_class", where) > 0)
        H5Dvlen_reclaim(native.id(), space.id(), H5P_DEFAULT, buffer.data());
    return 0;
}

herr_t visit_object(hid_t root, const char* name, const H5O_info_t* info, void* client) {
    auto* visit = static_cast<Visit*>(client);
    const std::string where = visit->filename + ":/" + (std::string(name) == "." ? "" : name);
    try {
        Handle object(check(H5Oopen(root, name, H5P_DEFAULT), "H5Oopen", where), H5Oclose);
        if (info->type == H5O_TYPE_DATASET) read_dataset(object.id(), where);
        hsize_t index = 0;
        Visit attributes{where, {}};
        check(H5Aiterate2(object.id(), H5_INDEX_NAME, H5_ITER_INC, &index, read_attribute,
                          &attributes),
              "H5Aiterate2", where);
    } catch (const std::exception& e) {
        visit->error = e.what();
        return 1; // stop at the first error
    }
    return 0;
}

} // namespace

std::string read_everything(const std::string& filename) noexcept {
    try {
        silence_errors();
        if (!File::is_hdf5(filename)) return "'" + filename + "' is not an HDF5 file";
        const File file = File::open_read_only(filename);
        Visit visit{filename, {}};
        const herr_t result = H5Ovisit(file.id(), H5_INDEX_NAME, H5_ITER_INC, visit_object, &visit);
        if (!visit.error.empty()) {
            H5Eclear2(H5E_DEFAULT);
            return visit.error;
        }
        if (result < 0) fail("H5Ovisit", filename);
        return {};
    } catch (const std::exception& e) {
        return e.what();
    } catch (...) {
        return "unknown error reading '" + filename + "'";
    }
}

void check_text(const std::string& text, const std::string& what) {
    const std::size_t at = io::detail::first_bad_utf8(text);
    if (at == std::string::npos) return;
    const auto byte = static_cast<unsigned char>(text[at]);
    if (byte == 0)
        throw std::invalid_argument(what + " holds a NUL character at byte " +
                                    std::to_string(at + 1));
    char hex[8];
    std::snprintf(hex, sizeof hex, "0x%02X", byte);
    throw std::invalid_argument(what + " is not valid UTF-8 at byte " + std::to_string(at + 1) +
                                " (" + hex + ")");
}

} // namespace wakesweep::io::hdf5
