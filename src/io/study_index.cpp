#include "wakesweep/io/study_index.hpp"

#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/hdf5.hpp"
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

std::vector<Column> columns(const Study& s,
                            const std::vector<std::optional<study::CaseResult>>& rows) {
    const std::size_t n = s.cases.size();
    const double nan = std::numeric_limits<double>::quiet_NaN();
    std::vector<Column> out;
    Column index{"index",
                 "1",
                 "position of the case in the sweep's expansion order",
                 Column::Kind::integer,
                 {},
                 {},
                 {}};
    Column id{"id",
              "",
              "case id: FNV-1a 64 hash of the canonical parameters; file cases/<id>.h5",
              Column::Kind::text,
              {},
              {},
              {}};
    Column status{"status",
                  "",
                  "completed | diverged | failed | interrupted | pending",
                  Column::Kind::text,
                  {},
                  {},
                  {}};
    Column message{"message", "", "why the case ended", Column::Kind::text, {}, {}, {}};
    Column wall{"wall_time", "s", "wall time of the simulation", Column::Kind::real, {}, {}, {}};
    Column steps{"steps", "1", "time steps taken", Column::Kind::integer, {}, {}, {}};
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
    for (std::size_t k = 0; k < s.swept_keys.size(); ++k) {
        Column c{s.swept_keys[k],
                 "",
                 "swept parameter " + s.swept_keys[k] + " (units as its key in docs/case-file.md)",
                 Column::Kind::real,
                 {},
                 {},
                 {}};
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
    const auto info = study::metric_info();
    for (std::size_t m = 0; m < info.size(); ++m) {
        Column c{info[m].name, info[m].units, info[m].long_name, Column::Kind::real, {}, {}, {}};
        for (std::size_t i = 0; i < n; ++i) {
            const std::optional<study::CaseResult>& r = rows[i];
            c.reals.push_back(r && m < r->metrics.size() ? r->metrics[m] : nan);
        }
        out.push_back(std::move(c));
    }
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
void write_strings(const hdf5::File& file, const std::string& name,
                   const std::vector<std::string>& values) {
    const std::string where = file.filename() + ":/" + name;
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

void write_h5(const std::string& path, const Study& s, const std::vector<Column>& cols) {
    hdf5::File file = hdf5::File::create(path);
    file.set_attribute("title", "wakesweep study index: one row per case");
    file.set_attribute("study", s.name);
    file.set_attribute("study_file", s.file);
    file.set_attribute("description", s.description);
    file.set_attribute("wakesweep_version", library_version());
    file.set_attribute("cases", static_cast<std::int64_t>(s.cases.size()));
    std::string keys;
    for (const std::string& k : s.swept_keys) keys += (keys.empty() ? "" : ",") + k;
    file.set_attribute("swept_keys", keys);
    {
        const hdf5::DataSet dimension =
            hdf5::create_netcdf_dimension(file, "case", s.cases.size(), false);
        for (const Column& c : cols) {
            hdf5::DataSet d;
            switch (c.kind) {
            case Column::Kind::real:
                d = file.create_fixed<double>(c.name, std::span<const double>(c.reals));
                break;
            case Column::Kind::integer:
                d = file.create_fixed<std::int64_t>(c.name,
                                                    std::span<const std::int64_t>(c.integers));
                break;
            case Column::Kind::text:
                write_strings(file, c.name, c.texts);
                d = file.open_dataset(c.name);
                break;
            }
            if (!c.units.empty()) d.set_attribute("units", c.units);
            d.set_attribute("long_name", c.long_name);
            d.attach_scale(dimension, 0);
        }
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
                       const std::vector<std::optional<study::CaseResult>>& rows) {
    if (rows.size() != study.cases.size())
        throw std::invalid_argument("write_study_index: one row per case expected");
    const std::vector<Column> cols = columns(study, rows);
    const std::filesystem::path dir(directory);
    const std::string h5 = (dir / "study.h5").string();
    const std::string csv = (dir / "summary.csv").string();
    const std::string h5_part = unique_part(h5);
    const std::string csv_part = unique_part(csv);
    try {
        write_h5(h5_part, study, cols);
        write_csv(csv_part, cols, study.cases.size());
        std::filesystem::rename(h5_part, h5);
        std::filesystem::rename(csv_part, csv);
    } catch (...) {
        std::error_code ignored;
        std::filesystem::remove(h5_part, ignored);
        std::filesystem::remove(csv_part, ignored);
        throw;
    }
}

} // namespace wakesweep::io
