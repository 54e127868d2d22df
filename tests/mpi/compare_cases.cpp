// Compares the case files of two study output directories dataset by dataset, bit for bit:
// every dataset of the root group (time histories), of group `wake` (snapshots) and of group
// `checkpoint` (the final state, with its attributes), plus the status, message and steps
// attributes. Attributes that record how a case was run (wall_time,
// the config's solver.threads) are not compared. Exit 0 when all match, 1 otherwise.
//   wakesweep_compare_cases DIR_A DIR_B
#include "wakesweep/io/hdf5.hpp"

#include <hdf5.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using namespace wakesweep::io;

namespace {

herr_t collect(hid_t, const char* name, const H5L_info_t*, void* data) {
    static_cast<std::vector<std::string>*>(data)->push_back(name);
    return 0;
}

// Datasets directly under `group` ("/" or "/wake").
std::vector<std::string> datasets(const hdf5::File& file, const std::string& group) {
    std::vector<std::string> links;
    hsize_t index = 0;
    if (H5Literate_by_name(file.id(), group.c_str(), H5_INDEX_NAME, H5_ITER_INC, &index, collect,
                           &links, H5P_DEFAULT) < 0)
        throw std::runtime_error("cannot list " + group + " of " + file.filename());
    std::vector<std::string> out;
    for (const std::string& name : links) {
        const std::string path = group == "/" ? name : group + "/" + name;
        H5O_info_t info;
        if (H5Oget_info_by_name2(file.id(), path.c_str(), &info, H5O_INFO_BASIC, H5P_DEFAULT) >=
                0 &&
            info.type == H5O_TYPE_DATASET)
            out.push_back(path);
    }
    return out;
}

bool same_bytes(const hdf5::File& a, const hdf5::File& b, const std::string& path) {
    const hdf5::DataSet da = a.open_dataset(path);
    const hdf5::DataSet db = b.open_dataset(path);
    const hid_t ta = H5Dget_type(da.id());
    const bool integer = H5Tget_class(ta) == H5T_INTEGER;
    H5Tclose(ta);
    if (integer) return da.read<std::int64_t>() == db.read<std::int64_t>();
    const std::vector<double> va = da.read<double>();
    const std::vector<double> vb = db.read<double>();
    return va.size() == vb.size() &&
           (va.empty() || std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)) == 0);
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s DIR_A DIR_B\n", argv[0]);
        return 2;
    }
    const fs::path a = fs::path(argv[1]) / "cases";
    const fs::path b = fs::path(argv[2]) / "cases";
    std::set<std::string> names_a, names_b;
    for (const auto& e : fs::directory_iterator(a))
        if (e.path().extension() == ".h5") names_a.insert(e.path().filename().string());
    for (const auto& e : fs::directory_iterator(b))
        if (e.path().extension() == ".h5") names_b.insert(e.path().filename().string());
    if (names_a != names_b || names_a.empty()) {
        std::fprintf(stderr, "different case files: %zu in %s, %zu in %s\n", names_a.size(),
                     a.c_str(), names_b.size(), b.c_str());
        return 1;
    }
    std::size_t compared = 0;
    int failures = 0;
    for (const std::string& name : names_a) {
        const hdf5::File fa = hdf5::File::open_read_only((a / name).string());
        const hdf5::File fb = hdf5::File::open_read_only((b / name).string());
        for (const char* attribute : {"status", "message"})
            if (fa.string_attribute(attribute) != fb.string_attribute(attribute)) {
                std::fprintf(stderr, "%s: attribute %s differs\n", name.c_str(), attribute);
                ++failures;
            }
        if (fa.int64_attribute("steps") != fb.int64_attribute("steps")) {
            std::fprintf(stderr, "%s: steps differ\n", name.c_str());
            ++failures;
        }
        const auto all_datasets = [](const hdf5::File& f) {
            std::vector<std::string> out = datasets(f, "/");
            for (const char* group : {"/wake", "/checkpoint"}) {
                if (!f.has_link(group + 1)) continue;
                const std::vector<std::string> more = datasets(f, group);
                out.insert(out.end(), more.begin(), more.end());
            }
            return out;
        };
        const std::vector<std::string> paths = all_datasets(fa);
        if (paths != all_datasets(fb)) {
            std::fprintf(stderr, "%s: different datasets\n", name.c_str());
            ++failures;
            continue;
        }
        if (fa.has_link("checkpoint")) {
            const hdf5::Group ca = fa.open_group("checkpoint"), cb = fb.open_group("checkpoint");
            for (const std::string& attribute : ca.attribute_names()) {
                const double x = ca.double_attribute(attribute);
                const double y = cb.has_attribute(attribute) ? cb.double_attribute(attribute) : 0.0;
                if (!cb.has_attribute(attribute) || std::memcmp(&x, &y, sizeof x) != 0) {
                    std::fprintf(stderr, "%s: checkpoint attribute %s differs\n", name.c_str(),
                                 attribute.c_str());
                    ++failures;
                }
            }
        }
        for (const std::string& path : paths) {
            ++compared;
            if (!same_bytes(fa, fb, path)) {
                std::fprintf(stderr, "%s: dataset %s differs\n", name.c_str(), path.c_str());
                ++failures;
            }
        }
    }
    std::printf("%zu case files, %zu datasets compared bit for bit, %d differences\n",
                names_a.size(), compared, failures);
    return failures == 0 ? 0 : 1;
}
