// io::CaseWriter and io::read_case_info: what is written is read back through the plain HDF5 C
// API (values exactly, attributes, H5DS attachment, creation-order tracking), the .part/rename
// protocol, and the netCDF-4 readers (xarray with netCDF4 and, when installed, h5netcdf).
// Values are stored as binary64, so every comparison of numbers here is exact.

#include "src/io/history_columns.hpp"
#include "support/cli_runner.hpp"
#include "wakesweep/io/case_writer.hpp"
#include "wakesweep/io/checkpoint_file.hpp"
#include "wakesweep/io/hdf5.hpp"

#include <H5DSpublic.h>
#include <hdf5.h>

#include <catch2/catch.hpp>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

namespace fs = std::filesystem;
using namespace wakesweep;

namespace {

fs::path scratch(const std::string& name) {
    return test::scratch_dir("case_writer", name);
}

using io::detail::k_history_columns;

// Sample i has column k (history_columns.hpp) equal to 100 i + k + 0.25, n_vortices 1000 + i,
// so any shuffled or shifted row shows.
model::HistorySample sample(int i) {
    model::HistorySample s;
    for (std::size_t k = 0; k < std::size(k_history_columns); ++k) {
        if (k_history_columns[k].real != nullptr)
            s.*(k_history_columns[k].real) = 100.0 * i + static_cast<double>(k) + 0.25;
        else
            s.*(k_history_columns[k].integer) = 1000 + i;
    }
    return s;
}

// The double columns a case without a gust writes, in the table's order.
std::vector<std::string> real_history_names() {
    std::vector<std::string> out;
    for (const io::detail::HistoryColumn& column : k_history_columns)
        if (column.real != nullptr && !column.gust_only) out.push_back(column.name);
    return out;
}

struct Wake {
    double time;
    std::vector<double> x, z, gamma;
};

// Snapshots of 3, 0 and 7 vortices: the empty one checks a zero run in the ragged array.
std::vector<Wake> wakes() {
    std::vector<Wake> out;
    const int sizes[] = {3, 0, 7};
    for (int j = 0; j < 3; ++j) {
        Wake w{0.5 * j, {}, {}, {}};
        for (int v = 0; v < sizes[j]; ++v) {
            w.x.push_back(10.0 * j + v);
            w.z.push_back(-10.0 * j - v);
            w.gamma.push_back(0.01 * (v + 1));
        }
        out.push_back(w);
    }
    return out;
}

void feed(model::Observer& observer, int rows) {
    for (int i = 0; i < rows; ++i) observer.history(sample(i));
    for (const Wake& w : wakes()) observer.wake({w.time, w.x, w.z, w.gamma});
}

io::CaseMetadata metadata() {
    io::CaseMetadata m;
    m.wakesweep_version = "9.9.9-test";
    m.config = "section:\n  sigma: 0.1\n";
    m.attributes = {
        {"case_id", "c0001"}, {"case_hash", "0123abcd"}, {"linear.flutter_speed", 31.5}};
    m.parameters = {{"section.sigma", "0.1"},
                    {"solver.dt", "1e-3"},
                    {"motion.type", "aeroelastic"},
                    {"odd", "1.5abc"}};
    return m;
}

// --- plain C API readers --------------------------------------------------------------------

struct Id {
    hid_t id;
    herr_t (*close)(hid_t);
    ~Id() {
        if (id >= 0) close(id);
    }
};

std::string c_string_attribute(hid_t owner, const char* name) {
    Id attribute{H5Aopen(owner, name, H5P_DEFAULT), H5Aclose};
    REQUIRE(attribute.id >= 0);
    Id type{H5Aget_type(attribute.id), H5Tclose};
    REQUIRE(H5Tget_class(type.id) == H5T_STRING);
    REQUIRE(H5Tis_variable_str(type.id) == 0); // netCDF NC_CHAR: fixed length
    std::string value(H5Tget_size(type.id), '\0');
    REQUIRE(H5Aread(attribute.id, type.id, value.data()) >= 0);
    while (!value.empty() && value.back() == '\0') value.pop_back();
    return value;
}

template <class T>
T c_numeric_attribute(hid_t owner, const char* name, hid_t memory_type, H5T_class_t expected) {
    Id attribute{H5Aopen(owner, name, H5P_DEFAULT), H5Aclose};
    REQUIRE(attribute.id >= 0);
    Id type{H5Aget_type(attribute.id), H5Tclose};
    REQUIRE(H5Tget_class(type.id) == expected);
    T value{};
    REQUIRE(H5Aread(attribute.id, memory_type, &value) >= 0);
    return value;
}

template <class T>
std::vector<T> c_read(hid_t dataset, hid_t memory_type) {
    Id space{H5Dget_space(dataset), H5Sclose};
    REQUIRE(H5Sget_simple_extent_ndims(space.id) == 1);
    hsize_t n = 0, max = 0;
    H5Sget_simple_extent_dims(space.id, &n, &max);
    CHECK(max == H5S_UNLIMITED);
    std::vector<T> values(n);
    if (n > 0)
        REQUIRE(H5Dread(dataset, memory_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) >= 0);
    return values;
}

hsize_t c_chunk(hid_t dataset) {
    Id dcpl{H5Dget_create_plist(dataset), H5Pclose};
    hsize_t chunk = 0;
    REQUIRE(H5Pget_chunk(dcpl.id, 1, &chunk) == 1);
    return chunk;
}

unsigned c_attribute_order(hid_t dataset) {
    Id dcpl{H5Dget_create_plist(dataset), H5Pclose};
    unsigned flags = 0;
    REQUIRE(H5Pget_attr_creation_order(dcpl.id, &flags) >= 0);
    return flags;
}

std::string netcdf_dimension_name(int length) {
    char number[16];
    std::snprintf(number, sizeof number, "%10d", length);
    return std::string("This is a netCDF dimension but not a netCDF variable.") + number;
}

void write_case(const fs::path& path, int rows, io::CaseWriterOptions options = {}) {
    options.durable = false;
    io::CaseWriter writer(path.string(), options);
    feed(writer, rows);
    writer.finish({model::CaseStatus::completed, "reached t_end", rows}, metadata());
}

bool python_has(const std::string& modules) {
    const std::string command = "/usr/bin/python3 -c 'import " + modules + "' > /dev/null 2>&1";
    return std::system(command.c_str()) == 0;
}

} // namespace

TEST_CASE("case file: histories, wake and attributes read back through the C API",
          "[io][case_writer]") {
    const fs::path dir = scratch("readback");
    const fs::path path = dir / "case.h5";
    io::CaseWriterOptions options;
    options.durable = false;
    // Small chunks: several whole-chunk flushes plus a remainder for every table.
    options.history_chunk = 4;
    options.snapshot_chunk = 2;
    options.vortex_chunk = 4;
    const int rows = 11;
    {
        io::CaseWriter writer(path.string(), options);
        feed(writer, rows);
        CHECK(writer.history_rows() == rows);
        CHECK(writer.snapshots() == 3);
        CHECK(fs::exists(writer.part_path()));
        CHECK_FALSE(fs::exists(path));
        writer.finish({model::CaseStatus::completed, "reached t_end", 123}, metadata());
        CHECK_FALSE(fs::exists(writer.part_path()));
        REQUIRE(fs::exists(path));
        CHECK_THROWS_AS(writer.history(sample(0)), std::logic_error);
    }
    REQUIRE(fs::exists(path)); // the destructor of a finished writer leaves the file

    Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
    REQUIRE(file.id >= 0);
    {
        // The root group holds the order flags (the file creation list does not report them).
        Id root{H5Gopen2(file.id, "/", H5P_DEFAULT), H5Gclose};
        Id gcpl{H5Gget_create_plist(root.id), H5Pclose};
        unsigned links = 0, attributes = 0;
        H5Pget_link_creation_order(gcpl.id, &links);
        H5Pget_attr_creation_order(gcpl.id, &attributes);
        CHECK(links == (H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED));
        CHECK(attributes == (H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED));
    }

    SECTION("root attributes") {
        CHECK(c_string_attribute(file.id, "status") == "completed");
        CHECK(c_string_attribute(file.id, "message") == "reached t_end");
        CHECK(c_numeric_attribute<std::int64_t>(file.id, "steps", H5T_NATIVE_INT64, H5T_INTEGER) ==
              123);
        CHECK(c_string_attribute(file.id, "wakesweep_version") == "9.9.9-test");
        CHECK(c_string_attribute(file.id, "config") == "section:\n  sigma: 0.1\n");
        CHECK(c_string_attribute(file.id, "case_id") == "c0001");
        CHECK(c_string_attribute(file.id, "case_hash") == "0123abcd");
        CHECK(c_numeric_attribute<double>(file.id, "linear.flutter_speed", H5T_NATIVE_DOUBLE,
                                          H5T_FLOAT) == 31.5);
    }

    SECTION("parameters group: numbers as doubles, other texts as strings") {
        Id group{H5Gopen2(file.id, "parameters", H5P_DEFAULT), H5Gclose};
        REQUIRE(group.id >= 0);
        CHECK(c_numeric_attribute<double>(group.id, "section.sigma", H5T_NATIVE_DOUBLE,
                                          H5T_FLOAT) == 0.1);
        CHECK(c_numeric_attribute<double>(group.id, "solver.dt", H5T_NATIVE_DOUBLE, H5T_FLOAT) ==
              1e-3);
        CHECK(c_string_attribute(group.id, "motion.type") == "aeroelastic");
        CHECK(c_string_attribute(group.id, "odd") == "1.5abc");
    }

    SECTION("histories on dimension time") {
        Id time{H5Dopen2(file.id, "time", H5P_DEFAULT), H5Dclose};
        REQUIRE(time.id >= 0);
        CHECK(H5DSis_scale(time.id) > 0);
        char name[32] = {};
        H5DSget_scale_name(time.id, name, sizeof name);
        CHECK(std::string(name) == "time");
        const std::vector<std::string> names = real_history_names();
        REQUIRE(names.size() == 16);
        for (int k = 0; k < 16; ++k) {
            INFO(names[k]);
            Id dataset{H5Dopen2(file.id, names[k].c_str(), H5P_DEFAULT), H5Dclose};
            REQUIRE(dataset.id >= 0);
            const std::vector<double> values = c_read<double>(dataset.id, H5T_NATIVE_DOUBLE);
            REQUIRE(values.size() == static_cast<std::size_t>(rows));
            for (int i = 0; i < rows; ++i) CHECK(values[i] == 100.0 * i + k + 0.25);
            CHECK(c_chunk(dataset.id) == 4);
            CHECK(c_attribute_order(dataset.id) == (H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED));
            CHECK_FALSE(c_string_attribute(dataset.id, "units").empty());
            CHECK_FALSE(c_string_attribute(dataset.id, "long_name").empty());
            if (k > 0) CHECK(H5DSis_attached(dataset.id, time.id, 0) > 0);
        }
        Id n_vortices{H5Dopen2(file.id, "n_vortices", H5P_DEFAULT), H5Dclose};
        Id type{H5Dget_type(n_vortices.id), H5Tclose};
        CHECK(H5Tget_class(type.id) == H5T_INTEGER);
        CHECK(H5Tget_size(type.id) == 8);
        const auto counts = c_read<std::int64_t>(n_vortices.id, H5T_NATIVE_INT64);
        REQUIRE(counts.size() == static_cast<std::size_t>(rows));
        for (int i = 0; i < rows; ++i) CHECK(counts[i] == 1000 + i);
        CHECK(H5DSis_attached(n_vortices.id, time.id, 0) > 0);

        Id ft{H5Dopen2(file.id, "Ft", H5P_DEFAULT), H5Dclose};
        const std::string ft_name = c_string_attribute(ft.id, "long_name");
        CHECK(ft_name.find("tau component") != std::string::npos);
        CHECK(ft_name.find("-F_tau") != std::string::npos);
        CHECK(ft_name.find("Kutta") != std::string::npos);
        CHECK(c_string_attribute(ft.id, "units") == "N/m");
        Id t{H5Dopen2(file.id, "time", H5P_DEFAULT), H5Dclose};
        CHECK(c_string_attribute(t.id, "units") == "s");
    }

    SECTION("wake: CF contiguous ragged array on netCDF dimensions without variables") {
        Id group{H5Gopen2(file.id, "wake", H5P_DEFAULT), H5Gclose};
        REQUIRE(group.id >= 0);
        {
            Id gcpl{H5Gget_create_plist(group.id), H5Pclose};
            unsigned links = 0, attributes = 0;
            H5Pget_link_creation_order(gcpl.id, &links);
            H5Pget_attr_creation_order(gcpl.id, &attributes);
            CHECK(links == (H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED));
            CHECK(attributes == (H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED));
        }
        Id snapshot{H5Dopen2(group.id, "snapshot", H5P_DEFAULT), H5Dclose};
        Id vortex{H5Dopen2(group.id, "vortex", H5P_DEFAULT), H5Dclose};
        REQUIRE(snapshot.id >= 0);
        REQUIRE(vortex.id >= 0);
        CHECK(H5DSis_scale(snapshot.id) > 0);
        CHECK(c_string_attribute(snapshot.id, "NAME") == netcdf_dimension_name(3));
        CHECK(c_string_attribute(vortex.id, "NAME") == netcdf_dimension_name(10));
        {
            Id space{H5Dget_space(vortex.id), H5Sclose};
            CHECK(H5Sget_simple_extent_npoints(space.id) == 10);
        }

        Id time{H5Dopen2(group.id, "time", H5P_DEFAULT), H5Dclose};
        Id count{H5Dopen2(group.id, "count", H5P_DEFAULT), H5Dclose};
        CHECK(c_read<double>(time.id, H5T_NATIVE_DOUBLE) == std::vector<double>{0.0, 0.5, 1.0});
        CHECK(c_read<std::int64_t>(count.id, H5T_NATIVE_INT64) ==
              std::vector<std::int64_t>{3, 0, 7});
        CHECK(c_string_attribute(count.id, "sample_dimension") == "vortex");
        CHECK(H5DSis_attached(time.id, snapshot.id, 0) > 0);
        CHECK(H5DSis_attached(count.id, snapshot.id, 0) > 0);

        std::vector<double> x, z, gamma;
        for (const Wake& w : wakes()) {
            x.insert(x.end(), w.x.begin(), w.x.end());
            z.insert(z.end(), w.z.begin(), w.z.end());
            gamma.insert(gamma.end(), w.gamma.begin(), w.gamma.end());
        }
        const std::pair<const char*, const std::vector<double>*> columns[] = {
            {"x", &x}, {"z", &z}, {"gamma", &gamma}};
        for (const auto& [name, expected] : columns) {
            INFO(name);
            Id dataset{H5Dopen2(group.id, name, H5P_DEFAULT), H5Dclose};
            REQUIRE(dataset.id >= 0);
            CHECK(c_read<double>(dataset.id, H5T_NATIVE_DOUBLE) == *expected);
            CHECK(H5DSis_attached(dataset.id, vortex.id, 0) > 0);
            CHECK_FALSE(H5DSis_attached(dataset.id, snapshot.id, 0) > 0);
            CHECK(c_string_attribute(dataset.id, "units") != "");
        }
    }
}

TEST_CASE("case file: a short case gets chunks of its own size, an empty one still opens",
          "[io][case_writer]") {
    const fs::path dir = scratch("short");
    write_case(dir / "short.h5", 3);
    {
        const io::hdf5::File file = io::hdf5::File::open_read_only((dir / "short.h5").string());
        const io::hdf5::DataSet hx = file.open_dataset("Hx");
        CHECK(hx.read<double>().size() == 3);
        Id h{H5Dopen2(file.id(), "Hx", H5P_DEFAULT), H5Dclose};
        CHECK(c_chunk(h.id) == 3); // not 4096: thousands of short cases stay small on disk
    }
    const fs::path empty = dir / "empty.h5";
    {
        io::CaseWriter writer(empty.string(), {.durable = false});
        writer.finish({model::CaseStatus::failed, "singular system at t = 0", 0}, metadata());
    }
    const io::hdf5::File file = io::hdf5::File::open_read_only(empty.string());
    CHECK(file.open_dataset("time").size() == 0);
    CHECK(file.open_dataset("n_vortices").read<std::int64_t>().empty());
    const io::hdf5::Group wake = file.open_group("wake");
    CHECK(wake.open_dataset("x").size() == 0);
    CHECK(wake.open_dataset("vortex").string_attribute("NAME") == netcdf_dimension_name(0));
    CHECK(file.string_attribute("status") == "failed");
}

TEST_CASE("case file: the .part grows as a long case runs (one chunk at a time)",
          "[io][case_writer]") {
    // Each full buffer is written and the file flushed, so the data of a running case is on
    // disk (before, HDF5 kept it in its chunk cache until close: a 70-minute case's .part
    // stayed at 96 bytes). 2000 rows of 17 columns in chunks of 64 rows: about 270 kB.
    const fs::path dir = scratch("growing");
    io::CaseWriter writer((dir / "case.h5").string(), {.history_chunk = 64, .durable = false});
    feed(writer, 2000);
    CHECK(fs::file_size(writer.part_path()) > 200'000);
    writer.abort();
}

TEST_CASE("case file: abort and an unfinished writer remove the .part", "[io][case_writer]") {
    const fs::path dir = scratch("abort");
    const fs::path path = dir / "case.h5";
    {
        io::CaseWriter writer(path.string(), {.durable = false});
        feed(writer, 5000); // more than a chunk: data already on disk
        REQUIRE(fs::exists(writer.part_path()));
        writer.abort();
        CHECK_FALSE(fs::exists(writer.part_path()));
        CHECK_THROWS_AS(writer.history(sample(0)), std::logic_error);
        CHECK_THROWS_AS(writer.finish({}, metadata()), std::logic_error);
    }
    {
        io::CaseWriter writer(path.string(), {.durable = false});
        feed(writer, 10);
        REQUIRE(fs::exists(writer.part_path()));
    }
    CHECK_FALSE(fs::exists(dir / "case.h5.part"));
    CHECK_FALSE(fs::exists(path));

    // A stale .part (a killed run) is truncated by the next writer, and finish replaces an
    // older finished file.
    { std::ofstream(dir / "case.h5.part") << "stale"; }
    write_case(path, 2);
    {
        io::CaseWriter writer(path.string(), {.durable = true});
        feed(writer, 1);
        writer.finish({model::CaseStatus::diverged, "|alpha| > 60 deg", 1}, metadata());
    }
    const io::CaseFileInfo info = io::read_case_info(path.string());
    CHECK(info.ok);
    CHECK(info.status == "diverged");
    CHECK_FALSE(fs::exists(dir / "case.h5.part"));
}

TEST_CASE("case file: a mismatched wake snapshot is refused", "[io][case_writer]") {
    const fs::path dir = scratch("mismatch");
    io::CaseWriter writer((dir / "case.h5").string(), {.durable = false});
    const std::vector<double> two{1, 2}, three{1, 2, 3};
    CHECK_THROWS_AS(writer.wake({0.0, two, three, two}), std::invalid_argument);
}

TEST_CASE("read_case_info: good, truncated, garbage, missing and unfinished files",
          "[io][case_writer]") {
    const fs::path dir = scratch("info");
    const fs::path good = dir / "good.h5";
    write_case(good, 5000); // ~0.8 MB, so a truncated copy loses real data

    const io::CaseFileInfo info = io::read_case_info(good.string());
    REQUIRE(info.ok);
    CHECK(info.error.empty());
    CHECK(info.status == "completed");
    CHECK(info.message == "reached t_end");
    CHECK(info.strings.at("case_hash") == "0123abcd");
    CHECK(info.strings.at("case_id") == "c0001");
    CHECK(info.numbers.at("linear.flutter_speed") == 31.5);
    CHECK(info.numbers.at("steps") == 5000);

    const auto size = fs::file_size(good);
    for (const double keep : {0.5, 0.999}) {
        INFO("kept fraction " << keep);
        const fs::path cut = dir / "truncated.h5";
        fs::copy_file(good, cut, fs::copy_options::overwrite_existing);
        fs::resize_file(cut, static_cast<std::uintmax_t>(keep * static_cast<double>(size)));
        const io::CaseFileInfo truncated = io::read_case_info(cut.string());
        CHECK_FALSE(truncated.ok);
        CHECK_FALSE(truncated.error.empty());
        CHECK(truncated.status.empty());
    }

    const fs::path garbage = dir / "garbage.h5";
    { std::ofstream(garbage) << "this is not an HDF5 file\n" << std::string(4096, 'x'); }
    CHECK_FALSE(io::read_case_info(garbage.string()).ok);

    const fs::path zero = dir / "zero.h5";
    { std::ofstream{zero}; }
    CHECK_FALSE(io::read_case_info(zero.string()).ok);

    CHECK_FALSE(io::read_case_info((dir / "missing.h5").string()).ok);

    // HDF5 but never finished: no status attribute.
    { io::hdf5::File::create((dir / "plain.h5").string()); }
    const io::CaseFileInfo plain = io::read_case_info((dir / "plain.h5").string());
    CHECK_FALSE(plain.ok);
    CHECK(plain.error.find("status") != std::string::npos);
}

TEST_CASE("hdf5 wrapper: errors name the call and the path, large and empty attributes",
          "[io][hdf5]") {
    const fs::path dir = scratch("wrapper");
    try {
        io::hdf5::File::open_read_only((dir / "nope.h5").string());
        FAIL("opened a missing file");
    } catch (const std::runtime_error& e) {
        const std::string what = e.what();
        CHECK(what.find("H5Fopen") != std::string::npos);
        CHECK(what.find("nope.h5") != std::string::npos);
    }
    const std::string path = (dir / "attrs.h5").string();
    const std::string big(200000, 'y'); // over the 64 KiB of a compact attribute
    {
        const io::hdf5::File file = io::hdf5::File::create(path);
        file.set_attribute("big", big);
        file.set_attribute("empty", std::string());
        file.set_attribute("n", std::int64_t{-7});
        file.set_attribute("n", std::int64_t{8}); // replaced
        CHECK_THROWS_AS(file.open_dataset("absent"), std::runtime_error);
        const std::vector<std::int64_t> ids{4, 5, 6};
        const io::hdf5::DataSet fixed = file.create_fixed<std::int64_t>("ids", ids);
        const std::vector<double> two{1.0, 2.0};
        CHECK_THROWS_AS(fixed.write<double>(two), std::runtime_error); // 2 values into 3
        const io::hdf5::DataSet axis =
            file.create_fixed<double>("axis", std::vector{0.0, 1.0, 2.0});
        axis.make_scale("axis");
        fixed.attach_scale(axis);
        CHECK(fixed.is_attached(axis));
        CHECK(axis.is_scale());
        CHECK_FALSE(fixed.is_scale());
    }
    const io::hdf5::File file = io::hdf5::File::open_read_only(path);
    CHECK(file.string_attribute("big") == big);
    CHECK(file.string_attribute("empty").empty());
    CHECK(file.int64_attribute("n") == 8);
    CHECK(file.attribute_names() == std::vector<std::string>{"big", "empty", "n"});
    CHECK(file.open_dataset("ids").read<std::int64_t>() == std::vector<std::int64_t>{4, 5, 6});
}

TEST_CASE("case file: 100k history rows and 100 snapshots of 10k vortices all land",
          "[io][case_writer]") {
    const fs::path dir = scratch("speed");
    std::vector<double> x(10000), z(10000), gamma(10000);
    for (std::size_t v = 0; v < x.size(); ++v) {
        x[v] = 0.001 * static_cast<double>(v);
        z[v] = -x[v];
        gamma[v] = 1e-3;
    }
    {
        io::CaseWriter writer((dir / "big.h5").string()); // durable: fsync included
        for (int i = 0; i < 100000; ++i) {
            writer.history(sample(i));
            if (i % 1000 == 999) writer.wake({1e-3 * i, x, z, gamma});
        }
        writer.finish({model::CaseStatus::completed, "", 100000}, metadata());
    }
    // Its speed (0.14-0.27 s measured) is a benchmark figure, not a test: the data must land.
    const io::hdf5::File file = io::hdf5::File::open_read_only((dir / "big.h5").string());
    CHECK(file.open_dataset("M_rk").size() == 100000);
    CHECK(file.open_group("wake").open_dataset("gamma").size() == 1000000);
}

// Built with += : GCC 12 gives a false -Wrestrict on chains of std::string operator+.
static fs::path thread_case(const fs::path& dir, int t, int c) {
    std::string name = "t";
    name += std::to_string(t);
    name += '_';
    name += std::to_string(c);
    name += ".h5";
    return dir / name;
}

TEST_CASE("case file: writers in two threads at once", "[io][case_writer]") {
    // The study runs one case per worker thread; HDF5 is the thread-safe build (a global lock),
    // its error handler is per thread (silenced in each).
    const fs::path dir = scratch("threads");
    std::vector<std::thread> workers;
    for (int t = 0; t < 2; ++t)
        workers.emplace_back([&dir, t] {
            for (int c = 0; c < 5; ++c) write_case(thread_case(dir, t, c), 3000 + c);
        });
    for (std::thread& worker : workers) worker.join();
    for (int t = 0; t < 2; ++t)
        for (int c = 0; c < 5; ++c) {
            const fs::path path = thread_case(dir, t, c);
            const io::CaseFileInfo info = io::read_case_info(path.string());
            CHECK(info.ok);
            CHECK(info.numbers.at("steps") == 3000 + c);
            const io::hdf5::File file = io::hdf5::File::open_read_only(path.string());
            const std::vector<double> hx = file.open_dataset("Hx").read<double>();
            REQUIRE(hx.size() == static_cast<std::size_t>(3000 + c));
            CHECK(hx.back() == 100.0 * (2999 + c) + 1 + 0.25);
        }
}

// netCDF-4 readers. The script asserts dims, variables, values and attributes and exits
// non-zero on any mismatch; h5netcdf is checked as well when it is installed.
TEST_CASE("case file: xarray opens it with the netCDF4 (and h5netcdf) engines",
          "[io][case_writer][python]") {
    if (!python_has("xarray, netCDF4")) {
        WARN("/usr/bin/python3 with xarray and netCDF4 not available: netCDF-4 check skipped");
        return;
    }
    const fs::path dir = scratch("xarray");
    write_case(dir / "case.h5", 11);
    {
        io::CaseWriter writer((dir / "empty.h5").string(), {.durable = false});
        writer.finish({model::CaseStatus::failed, "", 0}, metadata());
    }
    const fs::path script = dir / "check.py";
    std::string python_names = "names = [";
    for (const std::string& name : real_history_names()) python_names += "\"" + name + "\", ";
    python_names += "]";
    std::ofstream(script) << R"PY(
import sys
import numpy as np
import xarray as xr
import netCDF4

case, empty = sys.argv[1], sys.argv[2]
engines = ["netcdf4"]
try:
    import h5netcdf  # noqa: F401
    engines.append("h5netcdf")
except ImportError:
    pass
)PY" << python_names << R"PY(
for engine in engines:
    with xr.open_dataset(case, engine=engine) as ds:
        assert dict(ds.sizes) == {"time": 11}, dict(ds.sizes)
        assert set(ds.variables) == set(names) | {"n_vortices"}, set(ds.variables)
        assert list(ds.coords) == ["time"], list(ds.coords)
        for k, name in enumerate(names):
            assert ds[name].dims == ("time",), (name, ds[name].dims)
            expected = 100.0 * np.arange(11) + k + 0.25
            assert np.array_equal(ds[name].values, expected), name
            assert ds[name].attrs["units"] and ds[name].attrs["long_name"], name
        assert ds["time"].dtype == np.float64, ds["time"].dtype
        assert ds["n_vortices"].dtype == np.int64
        assert list(ds["n_vortices"].values) == list(range(1000, 1011))
        assert "Kutta" in ds["Ft"].attrs["long_name"]
        assert ds["Ft"].attrs["units"] == "N/m"
        assert ds.attrs["status"] == "completed", ds.attrs
        assert ds.attrs["message"] == "reached t_end"
        assert ds.attrs["case_hash"] == "0123abcd"
        assert ds.attrs["linear.flutter_speed"] == 31.5
        assert int(ds.attrs["steps"]) == 11
        assert ds.attrs["config"] == "section:\n  sigma: 0.1\n"
    with xr.open_dataset(case, group="wake", engine=engine) as wake:
        assert dict(wake.sizes) == {"snapshot": 3, "vortex": 10}, dict(wake.sizes)
        assert set(wake.variables) == {"time", "count", "x", "z", "gamma"}, set(wake.variables)
        assert wake["count"].dims == ("snapshot",) and wake["x"].dims == ("vortex",)
        assert list(wake["count"].values) == [3, 0, 7]
        assert wake["count"].attrs["sample_dimension"] == "vortex"
        assert np.array_equal(wake["time"].values, [0.0, 0.5, 1.0])
        # the ragged array splits into snapshots by the counts
        runs = np.split(wake["x"].values, np.cumsum(wake["count"].values)[:-1])
        assert [list(r) for r in runs] == [[0, 1, 2], [], [20, 21, 22, 23, 24, 25, 26]], runs
    with xr.open_dataset(case, group="parameters", engine=engine) as p:
        assert p.attrs["section.sigma"] == 0.1 and p.attrs["solver.dt"] == 1e-3, p.attrs
        assert p.attrs["motion.type"] == "aeroelastic" and p.attrs["odd"] == "1.5abc"
    with xr.open_dataset(empty, engine=engine) as ds:
        assert dict(ds.sizes) == {"time": 0}, dict(ds.sizes)
        assert ds.attrs["status"] == "failed" and ds.attrs["message"] == ""
    with xr.open_dataset(empty, group="wake", engine=engine) as wake:
        assert dict(wake.sizes) == {"snapshot": 0, "vortex": 0}, dict(wake.sizes)

# netCDF-C itself: unlimited dimensions, their lengths, the groups
with netCDF4.Dataset(case) as nc:
    assert nc.dimensions["time"].isunlimited() and len(nc.dimensions["time"]) == 11
    assert set(nc.groups) == {"wake", "parameters"}, set(nc.groups)
    w = nc.groups["wake"]
    assert len(w.dimensions["vortex"]) == 10 and w.dimensions["vortex"].isunlimited()
    assert len(w.dimensions["snapshot"]) == 3
    assert w.variables["x"].dimensions == ("vortex",)
print("netCDF-4 readers ok:", ", ".join(engines))
)PY";
    const std::string command = "/usr/bin/python3 " + script.string() + " " +
                                (dir / "case.h5").string() + " " + (dir / "empty.h5").string() +
                                " > " + (dir / "check.log").string() + " 2>&1";
    const int status = std::system(command.c_str());
    std::ifstream log(dir / "check.log");
    std::string output, line;
    while (std::getline(log, line)) output += line + "\n";
    INFO(output);
    CHECK(status == 0);
    if (!python_has("h5netcdf")) WARN("h5netcdf not installed: only the netCDF4 engine checked");
}

namespace {

// The names of the root datasets of an open file (groups left out), in creation order.
std::vector<std::string> root_datasets(hid_t file) {
    std::vector<std::string> names;
    const auto add = [](hid_t group, const char* name, const H5L_info_t*, void* data) -> herr_t {
        const hid_t object = H5Oopen(group, name, H5P_DEFAULT);
        if (object < 0) return -1;
        if (H5Iget_type(object) == H5I_DATASET)
            static_cast<std::vector<std::string>*>(data)->push_back(name);
        H5Oclose(object);
        return 0;
    };
    REQUIRE(H5Literate(file, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, add, &names) >= 0);
    return names;
}

struct Rows final : model::Observer {
    std::vector<model::HistorySample> rows;
    void history(const model::HistorySample& s) override { rows.push_back(s); }
    void wake(const model::WakeSnapshot&) override {}
};

} // namespace

// A column the writer stores but the replay of a resumed case does not read back (the bug of
// 4fe15ad: gust_velocity) fails here: every column is non-zero and distinct in every row, a
// gust case writes all of them, and the replayed samples must equal the written ones in every
// column of the table. The file's own dataset list must be the table's, so a dataset written
// outside the table fails too (and history_columns.hpp's static_assert fails the build for a
// HistorySample field without a column).
TEST_CASE("case file: every history column the writer stores replays to the written sample",
          "[io][case_writer][checkpoint]") {
    const fs::path path = scratch("replay_columns") / "case.h5";
    const int rows = 9;
    write_case(path, rows, {.history_chunk = 4, .gust_velocity = true});

    {
        Id file{H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose};
        REQUIRE(file.id >= 0);
        std::vector<std::string> table;
        for (const io::detail::HistoryColumn& column : k_history_columns)
            table.push_back(column.name);
        CHECK(root_datasets(file.id) == table);
    }

    Rows replayed;
    io::replay_case_file(path.string(), replayed);
    REQUIRE(replayed.rows.size() == static_cast<std::size_t>(rows));
    for (int i = 0; i < rows; ++i) {
        const model::HistorySample written = sample(i);
        const model::HistorySample& back = replayed.rows[static_cast<std::size_t>(i)];
        for (const io::detail::HistoryColumn& column : k_history_columns) {
            INFO("row " << i << ", column " << column.name);
            if (column.integer != nullptr) {
                CHECK(written.*(column.integer) != 0);
                CHECK(back.*(column.integer) == written.*(column.integer));
            } else {
                CHECK(written.*(column.real) != 0.0);
                CHECK(back.*(column.real) == written.*(column.real));
            }
        }
    }
}
