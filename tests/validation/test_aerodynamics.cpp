// Validation of the free-wake aerodynamics against independent references, each test citing
// its reference and tolerance: the steady flat plate, Wagner's indicial lift (paper Fig. 3),
// Theodorsen's harmonic loads, Kelvin's theorem, and convergence in the time step.
#include "support/collect.hpp"
#include "wakesweep/model/theodorsen.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace wakesweep;
using namespace wakesweep::model;
using testing::Collector;

namespace {

constexpr double k_deg = k_pi / 180.0;

CaseSpec sudden_start(double alpha_deg, double dt, double t_end, WakeModel wake) {
    CaseSpec c;
    c.flow.u_inf = 20.0, c.flow.rho = 1.225, c.section.chord = 1.0;
    c.motion.initial.alpha_deg = alpha_deg;
    c.solver.dt = dt, c.solver.t_end = t_end, c.solver.wake = wake;
    c.output.wake_every = 0;
    return c;
}

// Exact Wagner function at s = 2Ut/l (references.md, "Wagner function" table).
struct WagnerPoint {
    double s, phi;
};
constexpr WagnerPoint k_wagner[] = {{2, 0.66929}, {5, 0.78820}, {10, 0.87504}, {20, 0.93665}};

double value_at(const Collector& c, double t, double CaseSpec::*unused = nullptr) {
    (void)unused;
    const HistorySample* best = &c.rows.front();
    for (const auto& r : c.rows)
        if (std::abs(r.time - t) < std::abs(best->time - t)) best = &r;
    return best->Fn;
}

} // namespace

TEST_CASE("sudden start: the normal force approaches the steady flat plate",
          "[validation][steady]") {
    // Reference: steady potential flow with the Kutta condition (references.md, "Steady flat
    // plate"; paper Sec. V.B): F_n = rho pi l U^2 sin(a) cos(a), no trailing-edge suction.
    // The free-wake run reaches it like Wagner's 1/s tail, so fit c0 + c1/t + c2/t^2 to
    // s = 10..40 and compare c0. Tolerance 1 % (measured +0.7 % at every angle: the tail
    // extrapolation from s <= 40).
    for (double a : {5.0, 10.0, 20.0}) {
        const CaseSpec c = sudden_start(a, 2e-3, 1.0, WakeModel::free);
        const Collector out = testing::run(c);
        std::vector<double> t, f;
        double max_ft = 0, max_fn = 0;
        for (const auto& r : out.rows) {
            max_ft = std::max(max_ft, std::abs(r.Ft)), max_fn = std::max(max_fn, std::abs(r.Fn));
            if (r.time >= 0.25) t.push_back(r.time), f.push_back(r.Fn);
        }
        const double steady =
            c.flow.rho * k_pi * 1.0 * 400.0 * std::sin(a * k_deg) * std::cos(a * k_deg);
        const double c0 = testing::tail_fit(t, f);
        INFO("alpha " << a << ": fitted " << c0 << ", steady " << steady);
        CHECK(std::abs(c0 / steady - 1.0) < 0.01);
        // Ft vanishes with the Kutta condition at every stage (paper's footnote to Eq. 25).
        CHECK(max_ft < 1e-9 * max_fn);
    }
}

TEST_CASE("Wagner: indicial lift with a flat wake (paper Fig. 3)", "[validation][wagner]") {
    // Paper Fig. 3 case: alpha = 1 deg, u = 20 m/s, l = 1 m, flat wake, dt = 1e-3 s
    // (u dt / l = 0.02). Reference: exact Wagner function (references.md). Tolerance 2 % for
    // s >= 2 (issue 2); the default scheme measures ~0.2 %.
    const CaseSpec c = sudden_start(1.0, 1e-3, 0.5, WakeModel::flat);
    const Collector out = testing::run(c);
    const double ref = c.flow.rho * k_pi * 1.0 * 400.0 * 1.0 * k_deg;
    for (const auto& w : k_wagner) {
        const double ratio = value_at(out, w.s / 40.0) / ref;
        INFO("s = " << w.s << ": " << ratio << " vs Wagner " << w.phi);
        CHECK(std::abs(ratio / w.phi - 1.0) < 0.02);
    }
}

TEST_CASE("Wagner: halving the step changes the curve by less than the tolerance",
          "[validation][convergence]") {
    // dt = 1e-3 and 5e-4 s (the shed offset follows the step): the curves differ by less than
    // 0.5 % of the steady lift for s >= 2, a quarter of Wagner's 2 % tolerance. The paper's
    // scheme with its fixed delta = 0.1 moves by about 2 % (notes, "Numerics").
    const CaseSpec a = sudden_start(1.0, 1e-3, 0.3, WakeModel::flat);
    CaseSpec b = a;
    b.solver.dt = 5e-4;
    CaseSpec c = b;
    c.solver.dt = 2.5e-4;
    const Collector ra = testing::run(a), rb = testing::run(b), rc = testing::run(c);
    const double ref = a.flow.rho * k_pi * 400.0 * k_deg;
    double worst = 0, e1 = 0, e2 = 0;
    for (double s : {2.0, 5.0, 10.0}) {
        const double fa = value_at(ra, s / 40.0), fb = value_at(rb, s / 40.0),
                     fc = value_at(rc, s / 40.0);
        worst = std::max(worst, std::abs(fa - fb) / ref);
        e1 += std::abs(fa - fb), e2 += std::abs(fb - fc);
    }
    INFO("largest change " << worst << ", successive differences " << e1 << " " << e2);
    CHECK(worst < 0.005);
    // The differences shrink with the step (observed order > 0.5: at least square-root
    // convergence, the rate of the near-edge sheet's discretisation).
    CHECK(std::log2(e1 / e2) > 0.5);
}

namespace {

struct Harmonic {
    std::complex<double> lift, moment; // complex amplitudes, e^{i w t}
};

// Fits the last `fit_periods` periods of Fn and M: the centred loads at the sample times,
// and the Runge-Kutta-weighted step means at the step mid-times (what the equations of
// motion integrate).
void fit_loads(const Collector& out, double w, double t0, Harmonic& centred, Harmonic& stages,
               double dt) {
    std::vector<double> t, fn, m, tr, fr, mr;
    for (const auto& r : out.rows) {
        if (r.time < t0) continue;
        t.push_back(r.time), fn.push_back(r.Fn), m.push_back(r.M);
        tr.push_back(r.time - 0.5 * dt), fr.push_back(r.Fn_rk), mr.push_back(r.M_rk);
    }
    centred = {testing::harmonic_fit(t, fn, w), testing::harmonic_fit(t, m, w)};
    stages = {testing::harmonic_fit(tr, fr, w), testing::harmonic_fit(tr, mr, w)};
}

struct TheodorsenCase {
    bool pitch;
    double k;
    int periods;
    WakeModel wake;
};

void check_against_theodorsen(const TheodorsenCase& tc, SheddingScheme scheme, double tol_amp,
                              double tol_deg, bool expect_pass) {
    const double U = 20.0, l = 1.0, rho = 1.225, w = 2.0 * tc.k * U / l, f = w / (2.0 * k_pi);
    CaseSpec c;
    c.flow.u_inf = U, c.flow.rho = rho, c.section.chord = l;
    c.solver.dt = 0.025 * l / U; // u dt / l = 0.025 (issue 2's bound)
    c.solver.t_end = tc.periods / f;
    c.solver.wake = tc.wake;
    c.solver.shedding = scheme;
    if (scheme == SheddingScheme::fixed_position) c.solver.shed_offset = 0.1; // the paper's
    c.output.wake_every = 0;
    std::complex<double> h = 0, a = 0;
    if (tc.pitch) {
        c.motion.pitch = {1.0, f, 0.0}; // alpha = 1 deg sin(w t) = Re(-i e^{i w t}) deg
        a = std::complex<double>(0, -k_deg);
    } else {
        c.motion.plunge = {0.01, f, 0.0}; // Hz = 0.01 l sin(w t)
        h = std::complex<double>(0, -0.01);
    }
    const Collector out = testing::run(c);
    Harmonic centred, stages;
    fit_loads(out, w, c.solver.t_end - 1.0 / f, centred, stages, c.solver.dt);
    const HarmonicLoads ref = theodorsen_loads(h, a, w, U, l, rho);
    for (const auto& [name, got] : {std::pair{"centred", centred}, std::pair{"stages", stages}}) {
        const double amp_l = std::abs(got.lift) / std::abs(ref.lift) - 1.0;
        const double ph_l = std::arg(got.lift / ref.lift) / k_deg;
        const double amp_m = std::abs(got.moment) / std::abs(ref.moment) - 1.0;
        const double ph_m = std::arg(got.moment / ref.moment) / k_deg;
        INFO((tc.pitch ? "pitch" : "plunge")
             << " k = " << tc.k << " " << name << ": lift " << amp_l << ", " << ph_l
             << " deg; moment " << amp_m << ", " << ph_m << " deg");
        const bool pass = std::abs(amp_l) < tol_amp && std::abs(ph_l) < tol_deg &&
                          std::abs(amp_m) < tol_amp && std::abs(ph_m) < tol_deg;
        CHECK(pass == expect_pass);
    }
}

} // namespace

TEST_CASE("Theodorsen: harmonic pitch and plunge of small amplitude", "[validation][theodorsen]") {
    // Reference: Theodorsen's loads with the exact C(k) (NACA Report 496; theodorsen.hpp,
    // tested against references.md). Issue 2's tolerance: amplitude 3 %, phase 3 deg, default
    // scheme, u dt / l = 0.025, for the stage loads and the centred samples; the last period
    // of the run is fitted. Measured: within 0.4 % and 0.2 deg. k = 0.1 uses the flat wake
    // (linear theory's, and 3x cheaper over its long period); the others the free wake.
    const TheodorsenCase cases[] = {
        {true, 0.1, 2, WakeModel::flat}, {false, 0.1, 2, WakeModel::flat},
        {true, 0.5, 3, WakeModel::free}, {false, 0.5, 3, WakeModel::free},
        {true, 1.0, 4, WakeModel::free}, {false, 1.0, 4, WakeModel::free},
        {true, 1.5, 5, WakeModel::free}};
    for (const auto& tc : cases)
        check_against_theodorsen(tc, SheddingScheme::stage_kutta, 0.03, 3.0, true);
}

TEST_CASE("the paper's frozen-strength scheme misses Theodorsen at high k",
          "[validation][theodorsen]") {
    // Why the default differs from the paper (docs/numerics.md): with strengths frozen inside
    // each step and delta = 0.1 the loads the stages see under-predict the circulatory lift
    // (notes: pitch moment at k = 1.47 only 0.61-0.79 of Theodorsen). Same tolerance as
    // above; this scheme must fail it.
    check_against_theodorsen({true, 1.5, 5, WakeModel::free}, SheddingScheme::fixed_position, 0.03,
                             3.0, false);
}

TEST_CASE("Kelvin's theorem holds to round-off at every step", "[validation][kelvin]") {
    // Gamma_b + sum of wake circulation = Gamma_b0 (paper Eq. 19 with Kelvin's theorem), every
    // step, both shedding schemes, with an initial body circulation. Tolerance 1e-12 of the
    // largest circulation in the run.
    for (auto scheme : {SheddingScheme::stage_kutta, SheddingScheme::fixed_position}) {
        CaseSpec c = sudden_start(8.0, 2e-3, 0.2, WakeModel::free);
        c.motion.initial.Gamma_b = 0.7;
        c.motion.pitch = {3.0, 4.0, 30.0};
        c.solver.shedding = scheme;
        c.output.wake_every = 1;
        const Collector out = testing::run(c);
        REQUIRE(out.rows.size() == out.gamma_sums.size());
        double scale = 0, worst = 0;
        for (std::size_t i = 0; i < out.rows.size(); ++i) {
            scale = std::max(scale, std::abs(out.rows[i].Gamma_b));
            worst = std::max(worst, std::abs(out.rows[i].Gamma_b + out.gamma_sums[i] - 0.7));
        }
        CHECK(worst < 1e-12 * scale);
    }
}
