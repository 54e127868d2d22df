#include "wakesweep/io/checkpoint_file.hpp"

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/hdf5.hpp"

#include "checkpoint_hdf5.hpp"
#include "history_columns.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <vector>

namespace wakesweep::io {

namespace {

// Scalar attributes of the group besides `step`, in this order (units in docs/case-file.md).
constexpr const char* k_scalars[] = {"time",
                                     "dt",
                                     "shed_offset",
                                     "Gamma_b0",
                                     "Hx",
                                     "Hz",
                                     "alpha",
                                     "Hx_dot",
                                     "Hz_dot",
                                     "alpha_dot",
                                     "nascent_x",
                                     "nascent_z",
                                     "nascent_gamma",
                                     "Fn_rk",
                                     "Ft_rk",
                                     "M_rk",
                                     "leading_edge_suction_rk"};

// The scalars of `c` in k_scalars order; the step's loads NaN when there are none (step 0),
// M_rk nose up positive as in the histories.
std::vector<double> scalars_of(const model::Checkpoint& c) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const bool v = c.loads_valid;
    return {c.time,
            c.dt,
            c.shed_offset,
            c.Gamma_b0,
            c.Hx,
            c.Hz,
            c.alpha,
            c.Hx_dot,
            c.Hz_dot,
            c.alpha_dot,
            c.nascent_x,
            c.nascent_z,
            c.nascent_gamma,
            v ? c.Fn : nan,
            v ? c.Ft : nan,
            v ? -c.M : nan,
            v ? c.leading_edge_suction : nan};
}

struct VortexColumn {
    const char* name;
    const char* units;
    const char* long_name;
};

constexpr VortexColumn k_vortex_columns[] = {
    {"x", "m", "position along x of a convected wake vortex at the checkpoint"},
    {"z", "m", "position along z (up) of a convected wake vortex at the checkpoint"},
    {"gamma", "m2/s", "circulation of a convected wake vortex, counter-clockwise positive"},
};

} // namespace

namespace detail {

void write_checkpoint(const hdf5::Location& file, const model::Checkpoint& c) {
    hdf5::Group group = file.create_group("checkpoint");
    group.set_attribute("step", c.step);
    const std::vector<double> values = scalars_of(c);
    for (std::size_t i = 0; i < std::size(k_scalars); ++i)
        group.set_attribute(k_scalars[i], values[i]);
    // The vortices on dimension `vortex`, stored as the wake group stores its own (an
    // unlimited netCDF dimension without variable, chunked datasets with checksums).
    const std::size_t n = c.x.size();
    hdf5::DataSet dimension = hdf5::create_netcdf_dimension(group, "vortex", 0, true);
    hdf5::ChunkedOptions options;
    options.chunk = std::max<hsize_t>(n, 1);
    const std::vector<double>* columns[] = {&c.x, &c.z, &c.gamma};
    for (std::size_t i = 0; i < 3; ++i) {
        hdf5::DataSet d = group.create_chunked<double>(k_vortex_columns[i].name, options);
        d.set_attribute("units", k_vortex_columns[i].units);
        d.set_attribute("long_name", k_vortex_columns[i].long_name);
        d.attach_scale(dimension, 0);
        if (n > 0) d.append(std::span<const double>(columns[i]->data(), n));
        d.close();
    }
    hdf5::set_netcdf_dimension_length(dimension, n);
    dimension.close();
    group.close();
}

} // namespace detail

model::Checkpoint read_checkpoint(const std::string& path) {
    const hdf5::File file = hdf5::File::open_read_only(path);
    if (!file.has_link("checkpoint"))
        throw std::runtime_error("'" + path + "' has no checkpoint group");
    const hdf5::Group group = file.open_group("checkpoint");
    model::Checkpoint c;
    c.step = group.int64_attribute("step");
    double* fields[] = {&c.time,
                        &c.dt,
                        &c.shed_offset,
                        &c.Gamma_b0,
                        &c.Hx,
                        &c.Hz,
                        &c.alpha,
                        &c.Hx_dot,
                        &c.Hz_dot,
                        &c.alpha_dot,
                        &c.nascent_x,
                        &c.nascent_z,
                        &c.nascent_gamma,
                        &c.Fn,
                        &c.Ft,
                        &c.M,
                        &c.leading_edge_suction};
    for (std::size_t i = 0; i < std::size(k_scalars); ++i)
        *fields[i] = group.double_attribute(k_scalars[i]);
    c.loads_valid = !std::isnan(c.Fn);
    if (c.loads_valid)
        c.M = -c.M; // stored nose up positive
    else
        c.Fn = c.Ft = c.M = c.leading_edge_suction = 0.0;
    c.x = group.open_dataset("x").read<double>();
    c.z = group.open_dataset("z").read<double>();
    c.gamma = group.open_dataset("gamma").read<double>();
    if (c.z.size() != c.x.size() || c.gamma.size() != c.x.size())
        throw std::runtime_error("'" + path + "': checkpoint x, z and gamma differ in length");
    if (c.step < 0 || !(c.dt > 0.0))
        throw std::runtime_error("'" + path + "': checkpoint step or dt out of range");
    return c;
}

namespace {

// One history column as read back: its table entry and its values.
struct ReadColumn {
    const detail::HistoryColumn* column;
    std::vector<double> reals;
    std::vector<std::int64_t> integers;
    std::size_t size() const { return column->integer ? integers.size() : reals.size(); }
};

// The history rows of the file, every column of history_columns.hpp that it holds (a
// gust-only column when the case wrote it), as the writer was given them.
void replay_histories(const hdf5::File& file, const std::string& path, model::Observer& observer) {
    const bool gust = file.has_link("gust_velocity");
    std::vector<ReadColumn> columns;
    for (const detail::HistoryColumn& column : detail::k_history_columns) {
        if (!detail::history_column_written(column, gust)) continue;
        const hdf5::DataSet dataset = file.open_dataset(column.name);
        ReadColumn read{&column, {}, {}};
        if (column.integer)
            read.integers = dataset.read<std::int64_t>();
        else
            read.reals = dataset.read<double>();
        columns.push_back(std::move(read));
    }
    const std::size_t rows = columns.front().size();
    for (const ReadColumn& read : columns)
        if (read.size() != rows)
            throw std::runtime_error("'" + path + "': history dataset " + read.column->name +
                                     " differs in length from time");
    for (std::size_t i = 0; i < rows; ++i) {
        model::HistorySample s;
        for (const ReadColumn& read : columns) {
            if (read.column->integer)
                s.*(read.column->integer) = read.integers[i];
            else
                s.*(read.column->real) = read.reals[i];
        }
        observer.history(s);
    }
}

} // namespace

void replay_case_file(const std::string& path, model::Observer& observer) {
    const hdf5::File file = hdf5::File::open_read_only(path);
    replay_histories(file, path, observer);
    const hdf5::Group wake = file.open_group("wake");
    if (!wake.has_link("time")) return; // no snapshot written yet
    const std::vector<double> time = wake.open_dataset("time").read<double>();
    const std::vector<std::int64_t> n = wake.open_dataset("count").read<std::int64_t>();
    const std::vector<double> x = wake.open_dataset("x").read<double>();
    const std::vector<double> z = wake.open_dataset("z").read<double>();
    const std::vector<double> g = wake.open_dataset("gamma").read<double>();
    if (n.size() != time.size() || z.size() != x.size() || g.size() != x.size())
        throw std::runtime_error("'" + path + "': wake datasets differ in length");
    std::size_t offset = 0;
    for (std::size_t j = 0; j < time.size(); ++j) {
        const std::size_t m = static_cast<std::size_t>(n[j]);
        if (n[j] < 0 || offset + m > x.size())
            throw std::runtime_error("'" + path + "': wake/count runs past the vortices");
        observer.wake(model::WakeSnapshot{
            time[j], {x.data() + offset, m}, {z.data() + offset, m}, {g.data() + offset, m}});
        offset += m;
    }
}

RestartSource load_restart_source(const std::string& path) {
    const CaseFileInfo info = read_case_info(path);
    if (!info.ok) throw std::runtime_error(info.error);
    if (info.status != "completed" && info.status != "interrupted")
        throw std::runtime_error(
            "'" + path + "' ended " + info.status +
            (info.message.empty() ? std::string() : " (" + info.message + ")") +
            ": only the state of a completed or interrupted case can be continued");
    if (const std::string error = hdf5::read_everything(path); !error.empty())
        throw std::runtime_error("'" + path + "' does not read back whole: " + error);
    const auto config = info.strings.find("config");
    if (config == info.strings.end())
        throw std::runtime_error("'" + path + "' has no config attribute");
    RestartSource r;
    try {
        r.spec = parse_case_text(config->second, path + ":config");
    } catch (const std::exception& e) {
        throw std::runtime_error(std::string("its config does not parse: ") + e.what());
    }
    r.checkpoint = read_checkpoint(path);
    r.status = info.status;
    return r;
}

} // namespace wakesweep::io
