// `wakesweep verify DIR`: reads every case file of a study directory (and its index) in full,
// so that every chunk's Fletcher-32 checksum is checked, and lists the files that do not read
// back. Exit 0: all whole; 1: some corrupt (run `wakesweep run STUDY -o DIR --verify` to run
// their cases again); 2: DIR is no study directory.
#include "wakesweep/cli/commands.hpp"
#include "wakesweep/io/hdf5.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

struct VerifyArgs {
    std::string dir;
    bool quiet = false;
};

int verify_command(const VerifyArgs& args) {
    using namespace wakesweep;
    const fs::path dir(args.dir);
    std::error_code ec;
    if (!fs::is_directory(dir / "cases", ec)) {
        fmt::print(stderr,
                   "wakesweep verify: {} has no cases/ directory (not the output of "
                   "`wakesweep run`)\n",
                   dir.string());
        return cli::k_exit_bad_input;
    }
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir / "cases", ec))
        if (entry.path().extension() == ".h5") files.push_back(entry.path()); // never a .part
    std::sort(files.begin(), files.end());
    for (const char* index : {"study.h5"})
        if (fs::exists(dir / index, ec)) files.push_back(dir / index);
    std::size_t corrupt = 0;
    for (const fs::path& file : files) {
        const std::string error = io::hdf5::read_everything(file.string());
        if (error.empty()) {
            if (!args.quiet) fmt::print("ok       {}\n", file.string());
            continue;
        }
        ++corrupt;
        fmt::print("CORRUPT  {}: {}\n", file.string(), error);
    }
    fmt::print("wakesweep verify: {} file{} read back in full, {} corrupt{}\n", files.size(),
               files.size() == 1 ? "" : "s", corrupt,
               corrupt == 0 ? ""
                            : "; `wakesweep run STUDY -o DIR --verify` runs their cases again "
                              "(a corrupt study.h5 is rewritten by any run)");
    return corrupt == 0 ? cli::k_exit_ok : cli::k_exit_failed;
}

wakesweep::cli::CommandRunner add_verify(CLI::App& app) {
    auto args = std::make_shared<VerifyArgs>();
    CLI::App* sub = app.add_subcommand(
        "verify", "Read every case file of a study directory in full (checksums) and list the "
                  "corrupt ones");
    sub->add_option("DIR", args->dir, "output directory of `wakesweep run`")->required();
    sub->add_flag("-q,--quiet", args->quiet, "list only the corrupt files");
    return [args]() -> int { return verify_command(*args); };
}

} // namespace

WAKESWEEP_REGISTER_COMMAND("verify", add_verify)
