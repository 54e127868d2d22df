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

std::vector<Column> flutter_columns(const FlutterIndex& f) {
    const Study& s = *f.points;
    std::vector<Column> out;
    Column point = integer_column("point", "1", "boundary point: the case of the sweep searched");
    Column id = text_column("id", "id of the point's base case (its flow.u_inf is searched)");
    for (std::size_t p = 0; p < s.cases.size(); ++p) {
        point.integers.push_back(static_cast<std::int64_t>(s.cases[p].index));
        id.texts.push_back(s.cases[p].id);
    }
    out.push_back(std::move(point));
    out.push_back(std::move(id));
    swept_columns(s, out);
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

void write_h5(const std::string& path, const Study& s, const std::vector<Column>& cols,
              const std::vector<Column>* flutter, std::size_t points) {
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
                       const FlutterIndex* flutter) {
    if (rows.size() != study.cases.size())
        throw std::invalid_argument("write_study_index: one row per case expected");
    if (flutter != nullptr && (flutter->points == nullptr ||
                               flutter->boundaries.size() != flutter->points->cases.size() ||
                               flutter->linear.size() != flutter->points->cases.size()))
        throw std::invalid_argument(
            "write_study_index: one boundary and one linear reference per flutter point expected");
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
    try {
        write_h5(h5_part, study, cols, flutter != nullptr ? &flutter_cols : nullptr,
                 flutter != nullptr ? flutter->boundaries.size() : 0);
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
        throw;
    }
}

} // namespace wakesweep::io
