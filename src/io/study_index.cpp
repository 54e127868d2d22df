#include "wakesweep/io/study_index.hpp"

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/hdf5.hpp"
#include "wakesweep/io/provenance.hpp"
#include "wakesweep/study/metrics.hpp"

#include <fmt/format.h>

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

namespace wakesweep::io {

namespace {

// Unique among concurrent writers of one directory, on one host or several (shard jobs).
std::string unique_part(const std::string& path) {
    char host[256] = {};
    if (::gethostname(host, sizeof host - 1) != 0) host[0] = '\0';
    return fmt::format("{}.{}.{}.part", path, host, static_cast<long>(::getpid()));
}

bool parse_number(const std::string& text, double& value) {
    if (text.empty()) return false;
    const char* end = text.data() + text.size();
    const auto [stop, error] = std::from_chars(text.data(), end, value);
    return error == std::errc() && stop == end;
}

// One column of the index.
struct Column {
    std::string name;
    std::string units; // "" = none
    std::string long_name;
    enum class Kind { real, integer, text } kind = Kind::real;
    std::vector<double> reals;
    std::vector<std::int64_t> integers;
    std::vector<std::string> texts;
};

// Column of reals / integers / texts.
Column real_column(std::string name, std::string units, std::string long_name) {
    Column c;
    c.name = std::move(name), c.units = std::move(units), c.long_name = std::move(long_name);
    return c;
}
Column integer_column(std::string name, std::string units, std::string long_name) {
    Column c = real_column(std::move(name), std::move(units), std::move(long_name));
    c.kind = Column::Kind::integer;
    return c;
}
Column text_column(std::string name, std::string long_name) {
    Column c = real_column(std::move(name), "", std::move(long_name));
    c.kind = Column::Kind::text;
    return c;
}

// Swept-key columns: numbers when every value is one, else texts.
void swept_columns(const Study& s, std::vector<Column>& out) {
    for (std::size_t k = 0; k < s.swept_keys.size(); ++k) {
        Column c = real_column(s.swept_keys[k], "",
                               "swept parameter " + s.swept_keys[k] +
                                   " (units as its key in docs/case-file.md)");
        bool numeric = true;
        for (const StudyCase& sc : s.cases) {
            double v = 0;
            if (!parse_number(sc.swept[k], v)) numeric = false;
            c.reals.push_back(v);
            c.texts.push_back(sc.swept[k]);
        }
        c.kind = numeric ? Column::Kind::real : Column::Kind::text;
        out.push_back(std::move(c));
    }
}

std::vector<Column> columns(const Study& s,
                            const std::vector<std::optional<study::CaseResult>>& rows) {
    const std::size_t n = s.cases.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<Column> out;
    Column index =
        integer_column("index", "1", "position of the case in the sweep's expansion order");
    Column id = text_column(
        "id", "case id: FNV-1a 64 hash of the canonical parameters; file cases/<id>.h5");
    Column status = text_column("status", "completed | diverged | failed | interrupted | pending");
    Column message = text_column("message", "why the case ended");
    Column wall = real_column("wall_time", "s", "wall time of the simulation");
    Column steps = integer_column("steps", "1", "time steps taken");
    for (std::size_t i = 0; i < n; ++i) {
        const std::optional<study::CaseResult>& r = rows[i];
        index.integers.push_back(static_cast<std::int64_t>(s.cases[i].index));
        id.texts.push_back(s.cases[i].id);
        status.texts.push_back(r ? model::to_string(r->status) : "pending");
        message.texts.push_back(r ? r->message : "");
        wall.reals.push_back(r ? r->wall_time : nan);
        steps.integers.push_back(r ? r->steps : 0);
    }
    out.push_back(std::move(index));
    out.push_back(std::move(id));
    out.push_back(std::move(status));
    out.push_back(std::move(message));
    out.push_back(std::move(wall));
    out.push_back(std::move(steps));
    swept_columns(s, out);
    const std::size_t first = out.size();
    const study::Metrics pending; // all NaN
    study::visit_metrics(pending, [&](const study::MetricInfo& m, double) {
        out.push_back(real_column(m.name, m.units, m.long_name));
    });
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t column = first;
        study::visit_metrics(
            rows[i] ? rows[i]->metrics : pending,
            [&](const study::MetricInfo&, double value) { out[column++].reals.push_back(value); });
    }
    return out;
}

// The columns that name a sweep point: its case index, its id and the swept keys.
void point_columns(const Study& s, const char* point_description, const char* id_description,
                   std::vector<Column>& out) {
    Column point = integer_column("point", "1", point_description);
    Column id = text_column("id", id_description);
    for (const auto& c : s.cases) {
        point.integers.push_back(static_cast<std::int64_t>(c.index));
        id.texts.push_back(c.id);
    }
    out.push_back(std::move(point));
    out.push_back(std::move(id));
    swept_columns(s, out);
}

std::vector<Column> flutter_columns(const FlutterIndex& f) {
    const Study& s = *f.points;
    std::vector<Column> out;
    point_columns(s, "boundary point: the case of the sweep searched",
                  "id of the point's base case (its flow.u_inf is searched)", out);
    Column status = text_column(
        "status", "found | stable_in_range | unstable_at_min | unconverged | failed | searching");
    Column kind = text_column("kind", "onset: flutter | divergence | unknown | none");
    Column message = text_column("message", "what the search found, or why not");
    Column evaluations = integer_column("n_evaluations", "1", "cases run for this point");
    Column fs = real_column("flutter_speed", "m/s",
                            "flutter onset speed from the nonlinear free-wake runs");
    Column fsu = real_column("flutter_speed_uncertainty", "m/s",
                             "largest distance from flutter_speed to the bracket's ends");
    Column fsl = real_column("flutter_speed_low", "m/s", "bracket: highest stable speed");
    Column fsh = real_column("flutter_speed_high", "m/s", "bracket: lowest unstable speed");
    Column ff = real_column("flutter_frequency_hz", "Hz",
                            "frequency of the growing mode at the onset (nonlinear runs)");
    Column ffu = real_column("flutter_frequency_hz_uncertainty", "Hz",
                             "largest distance to the frequencies at the bracket's ends");
    Column ds = real_column("divergence_speed", "m/s",
                            "divergence onset speed from the nonlinear free-wake runs");
    Column dsu = real_column("divergence_speed_uncertainty", "m/s",
                             "largest distance from divergence_speed to the bracket's ends");
    Column lf = real_column("linear_flutter_speed_pk", "m/s",
                            "flutter speed of the section, p-k method, Theodorsen's C");
    Column lff = real_column("linear_flutter_frequency_hz_pk", "Hz",
                             "flutter frequency of the section, p-k method");
    Column ld = real_column("linear_divergence_speed", "m/s",
                            "static divergence speed of the section (linear theory)");
    Column ratio =
        real_column("ratio", "1", "nonlinear onset speed over the linear one of the same kind");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t p = 0; p < s.cases.size(); ++p) {
        const study::FlutterBoundary& b = f.boundaries[p];
        const model::LinearReference& linear = f.linear[p];
        const bool divergence = b.kind == study::OnsetKind::divergence;
        status.texts.push_back(study::to_string(b.status));
        kind.texts.push_back(study::to_string(b.kind));
        message.texts.push_back(b.message);
        evaluations.integers.push_back(static_cast<std::int64_t>(b.evaluations));
        fs.reals.push_back(divergence ? nan : b.speed);
        fsu.reals.push_back(divergence ? nan : b.uncertainty);
        fsl.reals.push_back(b.speed_low);
        fsh.reals.push_back(b.speed_high);
        ff.reals.push_back(divergence ? nan : b.frequency_hz);
        ffu.reals.push_back(divergence ? nan : b.frequency_uncertainty);
        ds.reals.push_back(divergence ? b.speed : nan);
        dsu.reals.push_back(divergence ? b.uncertainty : nan);
        lf.reals.push_back(linear.flutter_speed_pk);
        lff.reals.push_back(linear.flutter_frequency_hz_pk);
        ld.reals.push_back(linear.divergence_speed);
        ratio.reals.push_back(study::onset_ratio(b, linear));
    }
    for (Column* c : {&status, &kind, &message, &evaluations, &fs, &fsu, &fsl, &fsh, &ff, &ffu, &ds,
                      &dsu, &lf, &lff, &ld, &ratio})
        out.push_back(std::move(*c));
    return out;
}

void check(herr_t rc, const char* call, const std::string& where) {
    if (rc < 0) throw std::runtime_error(fmt::format("{} failed for {}", call, where));
}
hid_t check_id(hid_t id, const char* call, const std::string& where) {
    if (id < 0) throw std::runtime_error(fmt::format("{} failed for {}", call, where));
    return id;
}

// A 1-D dataset of variable-length UTF-8 strings (netCDF-4 NC_STRING), attribute creation
// order tracked as netCDF-4 needs; the wrapper (hdf5.hpp) holds numbers only.
void write_strings(const hdf5::Location& file, const std::string& name,
                   const std::vector<std::string>& values) {
    const std::string where = file.path() + "/" + name;
    const hdf5::Handle type(check_id(H5Tcopy(H5T_C_S1), "H5Tcopy", where), H5Tclose);
    check(H5Tset_size(type.id(), H5T_VARIABLE), "H5Tset_size", where);
    check(H5Tset_cset(type.id(), H5T_CSET_UTF8), "H5Tset_cset", where);
    const hsize_t size = values.size();
    const hdf5::Handle space(
        check_id(H5Screate_simple(1, &size, nullptr), "H5Screate_simple", where), H5Sclose);
    const hdf5::Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", where), H5Pclose);
    check(H5Pset_attr_creation_order(dcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
          "H5Pset_attr_creation_order", where);
    check(H5Pset_obj_track_times(dcpl.id(), false), "H5Pset_obj_track_times", where);
    // No Fletcher-32 here: HDF5 1.10 applies no filter to variable-length data.
    const hdf5::Handle dataset(check_id(H5Dcreate2(file.id(), name.c_str(), type.id(), space.id(),
                                                   H5P_DEFAULT, dcpl.id(), H5P_DEFAULT),
                                        "H5Dcreate2", where),
                               H5Dclose);
    std::vector<const char*> pointers;
    pointers.reserve(values.size());
    for (const std::string& v : values) pointers.push_back(v.c_str());
    if (!pointers.empty())
        check(H5Dwrite(dataset.id(), type.id(), H5S_ALL, H5S_ALL, H5P_DEFAULT, pointers.data()),
              "H5Dwrite", where);
}

hdf5::DataSet write_column(const hdf5::Location& where, const Column& c) {
    hdf5::DataSet d;
    switch (c.kind) {
    case Column::Kind::real:
        d = where.create_fixed<double>(c.name, std::span<const double>(c.reals));
        break;
    case Column::Kind::integer:
        d = where.create_fixed<std::int64_t>(c.name, std::span<const std::int64_t>(c.integers));
        break;
    case Column::Kind::text:
        write_strings(where, c.name, c.texts);
        d = where.open_dataset(c.name);
        break;
    }
    if (!c.units.empty()) d.set_attribute("units", c.units);
    d.set_attribute("long_name", c.long_name);
    return d;
}

// The columns as variables on a netCDF dimension of `where`; a column named like the
// dimension is its coordinate variable (the dimension scale itself).
void write_table(const hdf5::Location& where, const std::string& dimension_name, std::size_t length,
                 const std::vector<Column>& cols) {
    hdf5::DataSet dimension;
    for (const Column& c : cols)
        if (c.name == dimension_name) {
            dimension = write_column(where, c);
            dimension.make_scale(dimension_name);
        }
    if (!dimension.valid())
        dimension = hdf5::create_netcdf_dimension(where, dimension_name, length, false);
    for (const Column& c : cols)
        if (c.name != dimension_name) write_column(where, c).attach_scale(dimension, 0);
}

// ---------------------------------------------------------------------------------------------
// The bifurcation map: variables on (point, branch, step)
// ---------------------------------------------------------------------------------------------

// A variable of the map: a Column holding point-major [point][branch][step] values.
struct MapShape {
    std::size_t points = 0, branches = 0, steps = 0;
    std::size_t size() const { return points * branches * steps; }
};

// Writes `c` as a 3-D dataset on the dimensions (point, branch, step), netCDF-4 style.
void write_map_variable(const hdf5::Location& where, const Column& c, const MapShape& shape,
                        const hdf5::DataSet (&scales)[3]) {
    const std::string path = where.path() + "/" + c.name;
    const hsize_t dims[3] = {shape.points, shape.branches, shape.steps};
    const hdf5::Handle space(check_id(H5Screate_simple(3, dims, nullptr), "H5Screate_simple", path),
                             H5Sclose);
    const hdf5::Handle dcpl(check_id(H5Pcreate(H5P_DATASET_CREATE), "H5Pcreate", path), H5Pclose);
    check(H5Pset_attr_creation_order(dcpl.id(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED),
          "H5Pset_attr_creation_order", path);
    check(H5Pset_obj_track_times(dcpl.id(), false), "H5Pset_obj_track_times", path);
    hid_t file_type = H5T_IEEE_F64LE, mem_type = H5T_NATIVE_DOUBLE;
    hdf5::Handle text_type;
    std::vector<const char*> pointers;
    const void* data = c.reals.data();
    if (c.kind == Column::Kind::integer) {
        file_type = H5T_STD_I64LE, mem_type = H5T_NATIVE_INT64, data = c.integers.data();
    } else if (c.kind == Column::Kind::text) {
        text_type = hdf5::Handle(check_id(H5Tcopy(H5T_C_S1), "H5Tcopy", path), H5Tclose);
        check(H5Tset_size(text_type.id(), H5T_VARIABLE), "H5Tset_size", path);
        check(H5Tset_cset(text_type.id(), H5T_CSET_UTF8), "H5Tset_cset", path);
        file_type = mem_type = text_type.id();
        for (const std::string& t : c.texts) pointers.push_back(t.c_str());
        data = pointers.data();
    }
    {
        const hdf5::Handle dataset(
            check_id(H5Dcreate2(where.id(), c.name.c_str(), file_type, space.id(), H5P_DEFAULT,
                                dcpl.id(), H5P_DEFAULT),
                     "H5Dcreate2", path),
            H5Dclose);
        if (shape.size() > 0)
            check(H5Dwrite(dataset.id(), mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), "H5Dwrite",
                  path);
    }
    const hdf5::DataSet d = where.open_dataset(c.name);
    if (!c.units.empty()) d.set_attribute("units", c.units);
    d.set_attribute("long_name", c.long_name);
    for (unsigned k = 0; k < 3; ++k) d.attach_scale(scales[k], k);
}

// The index of a step's parameter value among the study's values (they are the same doubles).
std::size_t value_index(const study::BifurcationSettings& b, double parameter) {
    for (std::size_t v = 0; v < b.values.size(); ++v)
        if (b.values[v] == parameter) return v;
    return 0;
}

// The map's 3-D variables, point-major, in their order.
std::vector<Column> map_columns(const BifurcationIndex& m, const MapShape& shape) {
    const study::BifurcationSettings& settings = *m.points->bifurcation;
    Column parameter =
        real_column("parameter", "",
                    settings.parameter + ": the continuation parameter (units as its key in "
                                         "docs/case-file.md)");
    Column status = text_column(
        "status", "decayed | lco | diverged | not_settled | aperiodic | failed | pending");
    Column case_id = text_column("case_id", "the step's last case: cases/<case_id>.h5");
    Column aa = real_column("alpha_amplitude_deg", "deg",
                            "half peak-to-peak of alpha over the last (settled) segment");
    Column am = real_column("alpha_mean_deg", "deg", "time mean of alpha over the last segment");
    Column za = real_column("Hz_amplitude", "m", "half peak-to-peak of Hz over the last segment");
    Column zm = real_column("Hz_mean", "m", "time mean of Hz over the last segment");
    Column f = real_column("frequency_hz", "Hz",
                           "frequency of alpha over the last segment (crossings of its mean)");
    Column spread = real_column("cycle_spread", "1",
                                "spread of the single cycles' amplitudes over the amplitude");
    Column segments = integer_column("segments", "1", "cases run for this step");
    Column time = real_column("settle_time", "s", "simulated time of this step");
    Column message = text_column("message", "the last case's message");
    Column lco = real_column("linear_lco_amplitude_deg", "deg",
                             "describing function: stable LCO amplitude at this value "
                             "(linear.lco_amplitude_deg)");
    Column lcof = real_column("linear_lco_frequency_hz", "Hz",
                              "describing function: its frequency (linear.lco_frequency_hz)");
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (std::size_t p = 0; p < shape.points; ++p)
        for (std::size_t b = 0; b < shape.branches; ++b)
            for (std::size_t k = 0; k < shape.steps; ++k) {
                const study::BifurcationStep& st = m.steps[p][b][k];
                const model::LinearReference& lin =
                    m.linear[p][value_index(settings, st.parameter)];
                parameter.reals.push_back(st.parameter);
                status.texts.push_back(study::to_string(st.status));
                case_id.texts.push_back(st.evaluation && m.evaluations != nullptr &&
                                                *st.evaluation < m.evaluations->size()
                                            ? (*m.evaluations)[*st.evaluation].id
                                            : std::string());
                const bool measured = st.status != study::BifurcationStatus::pending;
                aa.reals.push_back(measured ? st.measures.alpha_amplitude_deg : nan);
                am.reals.push_back(measured ? st.measures.alpha_mean_deg : nan);
                za.reals.push_back(measured ? st.measures.Hz_amplitude : nan);
                zm.reals.push_back(measured ? st.measures.Hz_mean : nan);
                f.reals.push_back(measured ? st.measures.frequency_hz : nan);
                spread.reals.push_back(measured ? st.measures.cycle_spread : nan);
                segments.integers.push_back(static_cast<std::int64_t>(st.segments));
                time.reals.push_back(st.settle_time);
                message.texts.push_back(st.message);
                lco.reals.push_back(lin.lco_amplitude_deg);
                lcof.reals.push_back(lin.lco_frequency_hz);
            }
    std::vector<Column> out;
    for (Column* c : {&parameter, &status, &case_id, &aa, &am, &za, &zm, &f, &spread, &segments,
                      &time, &message, &lco, &lcof})
        out.push_back(std::move(*c));
    return out;
}

// The map's variables on `point` alone: the point, its id, the swept keys, linear theory.
std::vector<Column> map_point_columns(const BifurcationIndex& m) {
    const Study& s = *m.points;
    std::vector<Column> out;
    point_columns(s, "point of the sweep: its case's index",
                  "id of the point's case (without the continuation)", out);
    Column lf = real_column("linear_flutter_speed_p", "m/s",
                            "flutter speed of the point's section, exact p method (at the "
                            "first parameter value)");
    Column lfk = real_column("linear_flutter_speed_pk", "m/s",
                             "flutter speed of the point's section, p-k method");
    Column ld = real_column("linear_divergence_speed", "m/s",
                            "static divergence speed of the point's section (linear theory)");
    for (std::size_t p = 0; p < s.cases.size(); ++p) {
        const model::LinearReference& lin = m.linear[p].front();
        lf.reals.push_back(lin.flutter_speed_p);
        lfk.reals.push_back(lin.flutter_speed_pk);
        ld.reals.push_back(lin.divergence_speed);
    }
    out.push_back(std::move(lf));
    out.push_back(std::move(lfk));
    out.push_back(std::move(ld));
    return out;
}

MapShape map_shape(const BifurcationIndex& m) {
    return {m.points->cases.size(), m.branches.size(), m.points->bifurcation->values.size()};
}

void write_bifurcation_group(const hdf5::Location& file, const BifurcationIndex& m) {
    const MapShape shape = map_shape(m);
    const hdf5::Group group = file.create_group("bifurcation");
    group.set_attribute("title", "bifurcation map: one entry per point, branch and step");
    group.set_attribute("parameter", m.points->bifurcation->parameter);
    group.set_attribute("direction", study::to_string(m.points->bifurcation->direction));
    write_table(group, "point", shape.points, map_point_columns(m));
    Column branch = integer_column("branch", "1", "branch: 0 = the first of branch_direction");
    Column direction = text_column("branch_direction", "up (increasing values) | down");
    for (std::size_t b = 0; b < shape.branches; ++b) {
        branch.integers.push_back(static_cast<std::int64_t>(b));
        direction.texts.push_back(m.branches[b]);
    }
    write_table(group, "branch", shape.branches, {branch, direction});
    Column step = integer_column("step", "1", "position along the branch (its order of values)");
    for (std::size_t k = 0; k < shape.steps; ++k)
        step.integers.push_back(static_cast<std::int64_t>(k));
    write_table(group, "step", shape.steps, {step});
    const hdf5::DataSet scales[3] = {group.open_dataset("point"), group.open_dataset("branch"),
                                     group.open_dataset("step")};
    for (const Column& c : map_columns(m, shape)) write_map_variable(group, c, shape, scales);
}

// DIR/bifurcation.csv: one row per point, branch and step (point-major).
std::vector<Column> map_csv_columns(const BifurcationIndex& m) {
    const MapShape shape = map_shape(m);
    const std::vector<Column> per_point = map_point_columns(m);
    std::vector<Column> out;
    for (const Column& c : per_point) {
        Column e = c;
        e.reals.clear(), e.integers.clear(), e.texts.clear();
        for (std::size_t p = 0; p < shape.points; ++p)
            for (std::size_t i = 0; i < shape.branches * shape.steps; ++i) {
                if (!c.reals.empty()) e.reals.push_back(c.reals[p]);
                if (!c.integers.empty()) e.integers.push_back(c.integers[p]);
                if (!c.texts.empty()) e.texts.push_back(c.texts[p]);
            }
        out.push_back(std::move(e));
    }
    Column branch = text_column("branch", "up | down");
    Column step = integer_column("step", "1", "position along the branch");
    for (std::size_t p = 0; p < shape.points; ++p)
        for (std::size_t b = 0; b < shape.branches; ++b)
            for (std::size_t k = 0; k < shape.steps; ++k) {
                branch.texts.push_back(m.branches[b]);
                step.integers.push_back(static_cast<std::int64_t>(k));
            }
    out.push_back(std::move(branch));
    out.push_back(std::move(step));
    for (Column& c : map_columns(m, shape)) out.push_back(std::move(c));
    return out;
}

void write_h5(const std::string& path, const Study& s, const std::vector<Column>& cols,
              const std::vector<Column>* flutter, std::size_t points,
              const BifurcationIndex* bifurcation) {
    hdf5::File file = hdf5::File::create(path);
    file.set_attribute("title", "wakesweep study index: one row per case");
    file.set_attribute("study", s.name);
    file.set_attribute("study_file", s.file);
    file.set_attribute("description", s.description);
    file.set_attribute("wakesweep_version", library_version());
    write_provenance(file);
    file.set_attribute("cases", static_cast<std::int64_t>(s.cases.size()));
    std::string keys;
    for (const std::string& k : s.swept_keys) keys += (keys.empty() ? "" : ",") + k;
    file.set_attribute("swept_keys", keys);
    write_table(file, "case", s.cases.size(), cols);
    if (flutter != nullptr) {
        const hdf5::Group group = file.create_group("flutter");
        group.set_attribute("title", "flutter boundary: one row per point of the sweep");
        write_table(group, "point", points, *flutter);
    }
    if (bifurcation != nullptr) write_bifurcation_group(file, *bifurcation);
    file.close();
}

std::string csv_field(const std::string& text) {
    if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
    std::string out = "\"";
    for (const char ch : text) {
        if (ch == '"') out += '"';
        out += ch;
    }
    return out + "\"";
}

// Shortest round-trip text, always with a '.' or an exponent so that readers (pandas) see a
// float column; NaN as an empty field.
std::string csv_real(double v) {
    if (std::isnan(v)) return "";
    if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
    std::string text = fmt::format("{}", v);
    if (text.find_first_of(".e") == std::string::npos) text += ".0";
    return text;
}

void write_csv(const std::string& path, const std::vector<Column>& cols, std::size_t n) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot create " + path);
    for (std::size_t c = 0; c < cols.size(); ++c)
        out << (c == 0 ? "" : ",") << csv_field(cols[c].name);
    out << "\n";
    for (std::size_t i = 0; i < n; ++i) {
        for (std::size_t c = 0; c < cols.size(); ++c) {
            const Column& col = cols[c];
            if (c != 0) out << ',';
            switch (col.kind) {
            case Column::Kind::real:
                out << csv_real(col.reals[i]);
                break;
            case Column::Kind::integer:
                out << col.integers[i];
                break;
            case Column::Kind::text:
                out << csv_field(col.texts[i]);
                break;
            }
        }
        out << "\n";
    }
    out.close();
    if (!out) throw std::runtime_error("cannot write " + path);
}

} // namespace

void write_study_index(const std::string& directory, const Study& study,
                       const std::vector<std::optional<study::CaseResult>>& rows,
                       const FlutterIndex* flutter, const BifurcationIndex* bifurcation) {
    if (rows.size() != study.cases.size())
        throw std::invalid_argument("write_study_index: one row per case expected");
    if (flutter != nullptr && (flutter->points == nullptr ||
                               flutter->boundaries.size() != flutter->points->cases.size() ||
                               flutter->linear.size() != flutter->points->cases.size()))
        throw std::invalid_argument(
            "write_study_index: one boundary and one linear reference per flutter point expected");
    if (bifurcation != nullptr &&
        (bifurcation->points == nullptr || !bifurcation->points->bifurcation ||
         bifurcation->steps.size() != bifurcation->points->cases.size() ||
         bifurcation->linear.size() != bifurcation->points->cases.size()))
        throw std::invalid_argument(
            "write_study_index: the steps and linear references of every bifurcation point "
            "expected");
    const std::vector<Column> cols = columns(study, rows);
    std::vector<Column> flutter_cols;
    if (flutter != nullptr) flutter_cols = flutter_columns(*flutter);
    const std::filesystem::path dir(directory);
    const std::string h5 = (dir / "study.h5").string();
    const std::string csv = (dir / "summary.csv").string();
    const std::string flutter_csv = (dir / "flutter.csv").string();
    const std::string h5_part = unique_part(h5);
    const std::string csv_part = unique_part(csv);
    const std::string flutter_part = unique_part(flutter_csv);
    const std::string map_csv = (dir / "bifurcation.csv").string();
    const std::string map_part = unique_part(map_csv);
    try {
        write_h5(h5_part, study, cols, flutter != nullptr ? &flutter_cols : nullptr,
                 flutter != nullptr ? flutter->boundaries.size() : 0, bifurcation);
        if (bifurcation != nullptr) {
            const MapShape shape = map_shape(*bifurcation);
            write_csv(map_part, map_csv_columns(*bifurcation), shape.size());
            std::filesystem::rename(map_part, map_csv);
        }
        write_csv(csv_part, cols, study.cases.size());
        if (flutter != nullptr) write_csv(flutter_part, flutter_cols, flutter->boundaries.size());
        std::filesystem::rename(h5_part, h5);
        std::filesystem::rename(csv_part, csv);
        if (flutter != nullptr) std::filesystem::rename(flutter_part, flutter_csv);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(h5_part, ignored);
        std::filesystem::remove(csv_part, ignored);
        std::filesystem::remove(flutter_part, ignored);
        std::filesystem::remove(map_part, ignored);
        throw;
    }
}

} // namespace wakesweep::io
