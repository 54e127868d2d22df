// The far-wake model (solver.far_wake, far_wake.hpp) against the full wake, the reference it
// approximates (issue 11, docs/numerics.md): the paper's section (sigma 0.1, mu 0.05,
// f_z / f_alpha = 0.5) about alpha_e = 0 after a 0.5 deg pitch perturbation, dt = 2 ms, 1 s
// (25 and 20 chords of wake, 15-20 of them beyond a 5-chord far-wake distance), below flutter
// (20 m/s, decaying) and past it (25 m/s, growing). Tolerances, from the issue: normal force
// and moment within 0.1 % RMS of the full wake's, decay rate within 0.005 1/s (measured:
// 3e-5 and 7e-5 RMS, 6e-5 1/s); Kelvin's theorem Gamma_b + sum Gamma_j = Gamma_b0 to
// round-off with the amalgamated wake. The record is short for the test's sake; 6- to 20-s
// records are in docs/numerics.md and bench/ (long_record).
#include "wakesweep/model/far_wake.hpp"
#include "wakesweep/model/simulation.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace wakesweep::model;

namespace {
struct Record final : Observer {
    std::vector<double> t, Fn, M, alpha;
    double Gamma_b = 0, wake_sum = 0, wake_abs = 0;
    std::int64_t n_vortices = 0;
    void history(const HistorySample& s) override {
        t.push_back(s.time), Fn.push_back(s.Fn), M.push_back(s.M), alpha.push_back(s.alpha);
        Gamma_b = s.Gamma_b;
        n_vortices = s.n_vortices;
    }
    void wake(const WakeSnapshot& w) override {
        wake_sum = wake_abs = 0;
        for (const double g : w.gamma) wake_sum += g, wake_abs += std::abs(g);
    }
};

CaseSpec seed_case(double u, double far_distance) {
    CaseSpec c;
    c.section.chord = 1.0, c.section.sigma = 0.1, c.section.mu = 0.05;
    c.section.f_x_hz = 12.5, c.section.f_z_hz = 2.5, c.section.f_alpha_hz = 5.0;
    c.section.equilibrium.alpha_deg = 0.0;
    c.flow.u_inf = u;
    c.motion.type = MotionType::aeroelastic;
    c.motion.free = {true, true, true};
    c.motion.initial.alpha_deg = 0.5;
    c.solver.dt = 2e-3, c.solver.t_end = 1.0;
    c.solver.kernel = KernelKind::automatic;
    c.solver.far_wake.distance = far_distance;
    c.output.wake_every = 0;
    return c;
}

double rms_ratio(const std::vector<double>& a, const std::vector<double>& b) {
    double e = 0, r = 0;
    for (std::size_t k = 0; k < a.size(); ++k) e += (a[k] - b[k]) * (a[k] - b[k]), r += a[k] * a[k];
    return std::sqrt(e / r);
}

// Growth rate of |alpha| from a least-squares line through the log of its peaks after 0.3 s.
double growth_rate(const Record& r) {
    double n = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (std::size_t k = 1; k + 1 < r.alpha.size(); ++k) {
        const double a = std::abs(r.alpha[k]);
        if (r.t[k] < 0.3 || a < std::abs(r.alpha[k - 1]) || a < std::abs(r.alpha[k + 1])) continue;
        const double y = std::log(a);
        n += 1, sx += r.t[k], sy += y, sxx += r.t[k] * r.t[k], sxy += r.t[k] * y;
    }
    return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}
} // namespace

TEST_CASE("far wake: loads and decay rate of the full wake, Kelvin to round-off",
          "[validation][far_wake]") {
    for (const double u : {20.0, 25.0}) {
        Record full, far;
        Simulation(seed_case(u, 0.0)).run(full);
        Simulation(seed_case(u, 5.0)).run(far);
        INFO("u = " << u << " m/s, vortices " << full.n_vortices << " -> " << far.n_vortices);
        REQUIRE(far.t.size() == full.t.size());
        CHECK(far.n_vortices < full.n_vortices / 2); // the far wake was amalgamated
        CHECK(rms_ratio(full.Fn, far.Fn) < 1e-3);
        CHECK(rms_ratio(full.M, far.M) < 1e-3);
        CHECK(std::abs(growth_rate(full) - growth_rate(far)) < 0.005);
        // Kelvin: Gamma_b0 = 0 here.
        CHECK(std::abs(far.Gamma_b + far.wake_sum) <= 1e-13 * far.wake_abs);
    }
}

TEST_CASE("far-wake amalgamation conserves circulation and its first moment", "[far_wake]") {
    FarWakeSpec spec;
    spec.distance = 5.0, spec.spacing = 0.1;
    auto amalgamate = [&](std::vector<double>& x, std::vector<double>& z, std::vector<double>& g) {
        std::size_t m = x.size();
        for (int pass = 0; pass < 50; ++pass) // repeated, as every step does
            m = amalgamate_far_wake(x.data(), z.data(), g.data(), m, {0.5, 0.0}, {1.0, 0.0}, 1.0,
                                    spec);
        x.resize(m), z.resize(m), g.resize(m);
    };
    auto sheet = [](std::size_t n, double x0, double half_wave, std::vector<double>& x,
                    std::vector<double>& z, std::vector<double>& g) {
        // index 0 oldest (furthest downstream), 0.02 chords apart, sign changes every
        // half_wave chords
        x.resize(n), z.resize(n), g.resize(n);
        for (std::size_t j = 0; j < n; ++j) {
            x[j] = x0 - 0.02 * static_cast<double>(j);
            z[j] = 0.1 * std::sin(0.3 * x[j]);
            g[j] = 1e-3 * std::cos(k_pi * x[j] / half_wave) *
                   (1.0 + 0.1 * std::cos(static_cast<double>(j)));
        }
    };
    SECTION("merges keep sum G and sum G z to round-off") {
        std::vector<double> x, z, g;
        sheet(950, 19.5, 3.0, x, z, g); // 0.5 ... 19.5 chords behind the edge
        double G0 = 0, Mx0 = 0, Mz0 = 0, A = 0;
        for (std::size_t j = 0; j < x.size(); ++j)
            G0 += g[j], Mx0 += g[j] * x[j], Mz0 += g[j] * z[j], A += std::abs(g[j] * x[j]);
        const std::size_t n = x.size();
        amalgamate(x, z, g);
        double G = 0, Mx = 0, Mz = 0, Ag = 0;
        for (std::size_t j = 0; j < x.size(); ++j)
            G += g[j], Mx += g[j] * x[j], Mz += g[j] * z[j], Ag += std::abs(g[j]);
        INFO("vortices " << n << " -> " << x.size());
        CHECK(x.size() < n / 2);
        CHECK(std::abs(G - G0) <= 1e-14 * Ag);
        CHECK(std::abs(Mx - Mx0) <= 1e-13 * A);
        CHECK(std::abs(Mz - Mz0) <= 1e-13 * A);
    }
    SECTION("an oscillating wake keeps about one vortex per sign change far downstream") {
        std::size_t kept[2];
        for (int k = 0; k < 2; ++k) {
            std::vector<double> x, z, g;
            sheet(k == 0 ? 3000 : 12000, k == 0 ? 60.5 : 240.5, 1.0, x, z, g);
            double G0 = 0, Ag = 0;
            for (const double v : g) G0 += v, Ag += std::abs(v);
            amalgamate(x, z, g);
            double G = 0;
            for (const double v : g) G += v;
            CHECK(std::abs(G - G0) <= 1e-13 * Ag);                             // Kelvin
            for (std::size_t j = 1; j < x.size(); ++j) CHECK(x[j] < x[j - 1]); // order kept
            kept[k] = x.size();
        }
        INFO("60 chords: " << kept[0] << " vortices, 240 chords: " << kept[1]);
        // 250 within 5 chords, about D / spacing = 50 more, and one per sign change (every
        // chord): 56 and 236 changes beyond 5 chords
        CHECK(kept[0] < 250 + 50 + 56 + 20);
        CHECK(kept[1] < 250 + 50 + 236 + 20);
    }
}
