// Gust outputs (issue 13): a gust case file stores the history gust_velocity, the linear
// Duhamel peaks linear.gust_* and the gust keys in parameters; a case without a gust stores
// none of them and keeps its canonical parameters (so its case id) as before the keys existed.
#include "support/cli_runner.hpp"
#include "wakesweep/io/config.hpp"
#include "wakesweep/io/run_case.hpp"

#include <catch2/catch.hpp>
#include <hdf5.h>

#include <algorithm>

using namespace wakesweep;

TEST_CASE("gust outputs appear in gust cases only", "[engine][gust]") {
    const auto dir = test::scratch_dir("gust_outputs", "files");
    model::CaseSpec c;
    c.flow.u_inf = 10.0;
    c.motion.type = model::MotionType::aeroelastic, c.motion.free.x = false;
    c.section.equilibrium.alpha_deg = 0.0;
    c.solver.dt = 2e-3, c.solver.t_end = 0.2, c.output.wake_every = 0;
    for (bool gust : {false, true}) {
        c.gust.type = gust ? model::GustType::one_minus_cosine : model::GustType::none;
        c.gust.amplitude = 0.1, c.gust.length = 2.0;
        const std::string path = (dir / (gust ? "gust.h5" : "none.h5")).string();
        const model::CaseOutcome out = io::run_case_to_file(c, path, {});
        REQUIRE(out.status == model::CaseStatus::completed);
        const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
        REQUIRE(f >= 0);
        CHECK((H5Lexists(f, "gust_velocity", H5P_DEFAULT) > 0) == gust);
        CHECK((H5Aexists(f, "linear.gust_peak_lift") > 0) == gust);
        CHECK((H5Aexists(f, "linear.gust_peak_Hz_time") > 0) == gust);
        CHECK(H5Aexists(f, "linear.divergence_speed") > 0);
        const hid_t g = H5Gopen2(f, "parameters", H5P_DEFAULT);
        CHECK((H5Aexists(g, "gust.type") > 0) == gust);
        CHECK((H5Aexists(g, "gust.length") > 0) == gust);
        H5Gclose(g);
        H5Fclose(f);
        const io::Parameters p = io::canonical_parameters(c);
        const bool has_gust_key = std::any_of(
            p.begin(), p.end(), [](const auto& kv) { return kv.first.rfind("gust.", 0) == 0; });
        CHECK(has_gust_key == gust);
        CHECK((io::to_yaml(c).find("gust:") != std::string::npos) == gust);
    }
}
