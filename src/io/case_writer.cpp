#include "wakesweep/io/case_writer.hpp"

#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/io/provenance.hpp"

#include "checkpoint_hdf5.hpp"
#include "errno_text.hpp"
#include "history_columns.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <system_error>

namespace wakesweep::io {

namespace {

// One dataset of a table: its name and CF-style attributes.
struct ColumnSpec {
    const char* name;
    const char* units;
    const char* long_name;
    bool integer = false;                   // int64 instead of double
    const char* sample_dimension = nullptr; // CF ragged-array count variable
};

// Root datasets on dimension `time` (time is the coordinate variable): the columns of
// history_columns.hpp that this case writes, in its order.
std::vector<const detail::HistoryColumn*> case_history_columns(bool gust) {
    std::vector<const detail::HistoryColumn*> out;
    for (const detail::HistoryColumn& column : detail::k_history_columns)
        if (detail::history_column_written(column, gust)) out.push_back(&column);
    return out;
}

std::vector<ColumnSpec> column_specs(const std::vector<const detail::HistoryColumn*>& columns) {
    std::vector<ColumnSpec> out;
    for (const detail::HistoryColumn* c : columns)
        out.push_back({c->name, c->units, c->long_name, c->integer != nullptr});
    return out;
}

// Group `wake`, CF contiguous ragged array: per snapshot on `snapshot`, per vortex on `vortex`.
constexpr ColumnSpec k_snapshot_columns[] = {
    {"time", "s", "simulation time of the wake snapshot"},
    {"count", "1", "number of wake vortices in the snapshot (its run along vortex)", true,
     "vortex"},
};
constexpr ColumnSpec k_vortex_columns[] = {
    {"x", "m", "wake vortex position along x"},
    {"z", "m", "wake vortex position along z (up)"},
    {"gamma", "m2/s", "wake vortex circulation, counter-clockwise positive"},
};

struct Column {
    const ColumnSpec* spec = nullptr;
    std::vector<double> reals;
    std::vector<std::int64_t> integers;
    hdf5::DataSet dataset;

    std::size_t buffered() const { return spec->integer ? integers.size() : reals.size(); }
};

// Datasets sharing one unlimited dimension, buffered and written in whole chunks. Each table
// creates its datasets when it first writes, so that their chunk can fit a short case.
class Table {
  public:
    // coordinate: the first column is the dimension's coordinate variable (its scale);
    // otherwise a netCDF dimension without variable named `dimension` is made in `where` now,
    // so that the dimensions of a group come first and in a fixed order.
    Table(const hdf5::Location& where, std::span<const ColumnSpec> specs, std::string dimension,
          bool coordinate, std::size_t chunk)
        : m_where(&where), m_dimension(std::move(dimension)), m_coordinate(coordinate),
          m_chunk(std::max<std::size_t>(chunk, 1)) {
        for (const ColumnSpec& spec : specs) {
            Column column;
            column.spec = &spec;
            if (spec.integer)
                column.integers.reserve(m_chunk);
            else
                column.reals.reserve(m_chunk);
            m_columns.push_back(std::move(column));
        }
        if (!m_coordinate)
            m_dimension_dataset = hdf5::create_netcdf_dimension(where, m_dimension, 0, true);
    }

    Column& column(std::size_t i) { return m_columns[i]; }
    std::size_t buffered() const { return m_columns.front().buffered(); }
    bool full() const { return buffered() >= m_chunk; }
    std::uint64_t written() const { return m_written; }

    // Creates the datasets (once). exact: the table is complete, so a chunk holds exactly what
    // is buffered and a short case takes no more room than its data.
    void create(bool exact) {
        if (m_created) return;
        const hsize_t chunk =
            exact ? std::clamp<hsize_t>(buffered(), 1, m_chunk) : static_cast<hsize_t>(m_chunk);
        hdf5::ChunkedOptions options;
        options.chunk = chunk;
        for (Column& column : m_columns) {
            const ColumnSpec& spec = *column.spec;
            column.dataset = spec.integer
                                 ? m_where->create_chunked<std::int64_t>(spec.name, options)
                                 : m_where->create_chunked<double>(spec.name, options);
            column.dataset.set_attribute("units", spec.units);
            column.dataset.set_attribute("long_name", spec.long_name);
            if (spec.sample_dimension != nullptr)
                column.dataset.set_attribute("sample_dimension", spec.sample_dimension);
        }
        const hdf5::DataSet& scale = m_coordinate ? m_columns.front().dataset : m_dimension_dataset;
        if (m_coordinate) scale.make_scale(m_dimension);
        for (std::size_t i = m_coordinate ? 1 : 0; i < m_columns.size(); ++i)
            m_columns[i].dataset.attach_scale(scale, 0);
        m_created = true;
    }

    // Writes the buffered rows: all of them, or only whole chunks (so that every write but the
    // last covers whole chunks and HDF5 never rereads one).
    void flush(bool all) {
        create(all);
        const std::size_t n = all ? buffered() : buffered() / m_chunk * m_chunk;
        if (n == 0) return;
        for (Column& column : m_columns) {
            if (column.spec->integer)
                write_front(column.dataset, column.integers, n);
            else
                write_front(column.dataset, column.reals, n);
        }
        m_written += n;
        if (!m_coordinate) m_dimension_dataset.set_extent(m_written);
    }

    // Final length in the netCDF dimension's NAME.
    void close_dimension() {
        if (!m_coordinate) hdf5::set_netcdf_dimension_length(m_dimension_dataset, m_written);
    }

    void close() {
        for (Column& column : m_columns) column.dataset.close();
        m_dimension_dataset.close();
    }

  private:
    template <class T>
    static void write_front(const hdf5::DataSet& dataset, std::vector<T>& values, std::size_t n) {
        dataset.append(std::span<const T>(values.data(), n));
        values.erase(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(n));
    }

    const hdf5::Location* m_where;
    std::string m_dimension;
    bool m_coordinate;
    bool m_created = false;
    std::size_t m_chunk;
    std::vector<Column> m_columns;
    hdf5::DataSet m_dimension_dataset;
    std::uint64_t m_written = 0;
};

bool parse_number(const std::string& text, double& value) {
    if (text.empty()) return false;
    const char* end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    return error == std::errc() && stop == end;
}

void set_attribute(const hdf5::AttributeHolder& holder, const std::string& name,
                   const AttributeValue& value) {
    std::visit([&](const auto& v) { holder.set_attribute(name, v); }, value);
}

void fsync_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0)
        throw std::runtime_error("cannot open '" + path +
                                 "' to fsync it: " + detail::errno_text(errno));
    const int result = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (result != 0)
        throw std::runtime_error("cannot fsync '" + path + "': " + detail::errno_text(error));
}

} // namespace

struct CaseWriter::Impl {
    CaseWriterOptions options;
    std::string part;
    // Declaration order = reverse closing order: datasets, then groups, then the file.
    hdf5::File file;
    hdf5::Group wake_group;
    std::vector<const detail::HistoryColumn*> history_columns; // the fields of the samples
    std::vector<ColumnSpec> history_specs;                     // the Table's columns point into it
    Table history;
    Table snapshots;
    Table vortices;
    std::optional<model::Checkpoint> checkpoint; // written last by finish()

    Impl(std::string part_path, const CaseWriterOptions& opts)
        : options(opts), part(std::move(part_path)), file(hdf5::File::create(part)),
          wake_group(file.create_group("wake")),
          history_columns(case_history_columns(opts.gust_velocity)),
          history_specs(column_specs(history_columns)),
          history(file, history_specs, "time", true, opts.history_chunk),
          snapshots(wake_group, k_snapshot_columns, "snapshot", false, opts.snapshot_chunk),
          vortices(wake_group, k_vortex_columns, "vortex", false, opts.vortex_chunk) {}

    // A full buffer goes to HDF5 and HDF5's caches to the file, so that a long case's .part
    // grows as it runs (progress can be watched; the data is on disk, once per chunk).
    void flush_if_full(Table& table) {
        if (!table.full()) return;
        table.flush(false);
        file.flush();
    }

    void close() {
        history.close();
        snapshots.close();
        vortices.close();
        wake_group.close();
        file.close();
    }
};

CaseWriter::CaseWriter(std::string path, CaseWriterOptions options) : m_path(std::move(path)) {
    try {
        m_impl = std::make_unique<Impl>(m_path + ".part", options);
        m_impl->file.flush(); // the superblock and groups: a full disk shows here, not later
    } catch (const std::exception& e) {
        failed(e);
    }
}

void CaseWriter::failed(const std::exception& e) {
    m_error = e.what();
    abort();
    throw WriteError(m_error);
}

CaseWriter::~CaseWriter() {
    abort();
}

namespace {

void require_open(const void* impl, const std::string& path, const std::string& error) {
    if (!error.empty()) throw WriteError(error);
    if (impl == nullptr)
        throw std::logic_error("case writer for '" + path + "' is finished or aborted");
}

} // namespace

void CaseWriter::history(const model::HistorySample& sample) {
    require_open(m_impl.get(), m_path, m_error);
    Table& table = m_impl->history;
    const std::vector<const detail::HistoryColumn*>& columns = m_impl->history_columns;
    for (std::size_t i = 0; i < columns.size(); ++i) {
        if (columns[i]->integer != nullptr)
            table.column(i).integers.push_back(sample.*(columns[i]->integer));
        else
            table.column(i).reals.push_back(sample.*(columns[i]->real));
    }
    ++m_history_rows;
    try {
        m_impl->flush_if_full(table);
    } catch (const std::exception& e) {
        failed(e);
    }
}

void CaseWriter::wake(const model::WakeSnapshot& snapshot) {
    require_open(m_impl.get(), m_path, m_error);
    const std::size_t n = snapshot.x.size();
    if (snapshot.z.size() != n || snapshot.gamma.size() != n)
        throw std::invalid_argument("wake snapshot at t = " + std::to_string(snapshot.time) +
                                    " has x, z, gamma of different lengths");
    Table& per_snapshot = m_impl->snapshots;
    per_snapshot.column(0).reals.push_back(snapshot.time);
    per_snapshot.column(1).integers.push_back(static_cast<std::int64_t>(n));
    Table& per_vortex = m_impl->vortices;
    const std::span<const double> parts[] = {snapshot.x, snapshot.z, snapshot.gamma};
    for (std::size_t i = 0; i < 3; ++i) {
        std::vector<double>& buffer = per_vortex.column(i).reals;
        buffer.insert(buffer.end(), parts[i].begin(), parts[i].end());
    }
    ++m_snapshots;
    try {
        m_impl->flush_if_full(per_snapshot);
        m_impl->flush_if_full(per_vortex);
    } catch (const std::exception& e) {
        failed(e);
    }
}

void CaseWriter::set_checkpoint(const model::Checkpoint& checkpoint) {
    require_open(m_impl.get(), m_path, m_error);
    m_impl->checkpoint = checkpoint;
}

void CaseWriter::finish(const model::CaseOutcome& outcome, const CaseMetadata& metadata) {
    require_open(m_impl.get(), m_path, m_error);
    try {
        Impl& impl = *m_impl;
        impl.history.flush(true);
        impl.snapshots.flush(true);
        impl.vortices.flush(true);
        impl.snapshots.close_dimension();
        impl.vortices.close_dimension();

        const hdf5::File& file = impl.file;
        file.set_attribute("status", model::to_string(outcome.status));
        file.set_attribute("message", outcome.message);
        file.set_attribute("steps", outcome.steps);
        file.set_attribute("wakesweep_version", metadata.wakesweep_version.empty()
                                                    ? library_version()
                                                    : metadata.wakesweep_version);
        file.set_attribute("config", metadata.config);
        write_provenance(file);
        for (const auto& [name, value] : metadata.attributes) set_attribute(file, name, value);

        hdf5::Group parameters = file.create_group("parameters");
        for (const auto& [key, text] : metadata.parameters) {
            double number = 0;
            if (parse_number(text, number))
                parameters.set_attribute(key, number);
            else
                parameters.set_attribute(key, text);
        }
        parameters.close();
        if (impl.checkpoint) detail::write_checkpoint(file, *impl.checkpoint);

        impl.close();
        if (impl.options.durable) fsync_file(impl.part);
        std::filesystem::rename(impl.part, m_path);
        m_impl.reset();
    } catch (const std::invalid_argument& e) {
        abort(); // a text that is no valid attribute (hdf5::check_text): not a write error
        throw;
    } catch (const std::exception& e) {
        failed(e);
    }
}

void CaseWriter::abort() noexcept {
    if (!m_impl) return;
    const std::string part = m_impl->part;
    m_impl.reset(); // handles close themselves without throwing
    std::error_code ignored;
    std::filesystem::remove(part, ignored);
}

CaseFileInfo read_case_info(const std::string& path) noexcept {
    CaseFileInfo info;
    try {
        std::error_code error;
        if (!std::filesystem::exists(path, error)) {
            info.error = "no file '" + path + "'";
            return info;
        }
        if (!hdf5::File::is_hdf5(path)) {
            info.error = "'" + path + "' is not an HDF5 file";
            return info;
        }
        const hdf5::File file = hdf5::File::open_read_only(path);
        for (const std::string& name : file.attribute_names()) {
            switch (file.attribute_class(name)) {
            case hdf5::AttributeClass::string:
                info.strings[name] = file.string_attribute(name);
                break;
            case hdf5::AttributeClass::floating:
            case hdf5::AttributeClass::integer:
                info.numbers[name] = file.double_attribute(name);
                break;
            case hdf5::AttributeClass::other:
                break;
            }
        }
        const auto status = info.strings.find("status");
        if (status == info.strings.end()) {
            info.strings.clear();
            info.numbers.clear();
            info.error = "'" + path + "' has no status attribute (unfinished case file)";
            return info;
        }
        info.status = status->second;
        if (const auto message = info.strings.find("message"); message != info.strings.end())
            info.message = message->second;
        info.ok = true;
    } catch (const std::exception& e) {
        info = CaseFileInfo{};
        info.error = e.what();
    } catch (...) {
        info = CaseFileInfo{};
        info.error = "unknown error reading '" + path + "'";
    }
    return info;
}

} // namespace wakesweep::io
