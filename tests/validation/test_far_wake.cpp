// The far-wake model (solver.far_wake, far_wake.hpp) against the full wake, the reference it
// approximates (issue 11, docs/numerics.md): the paper's section (sigma 0.1, mu 0.05,
// f_z / f_alpha = 0.5) about alpha_e = 0 after a 0.5 deg pitch perturbation, dt = 2 ms, 1 s
// (25 and 20 chords of wake, 15-20 of them beyond a 5-chord far-wake distance), below flutter
// (20 m/s, decaying) and past it (25 m/s, growing). Tolerances, from the issue: normal force
// and moment within 0.1 % RMS of the full wake's, decay rate within 0.005 1/s (measured:
// 3e-5 and 7e-5 RMS, 6e-5 1/s); Kelvin's theorem Gamma_b + sum Gamma_j = Gamma_b0 to
// round-off with the amalgamated wake. The record is short for the test's sake; 20-s
// records against the full wake (FMM) are in docs/numerics.md and bench/ (long_record).
#include "wakesweep/model/far_wake.hpp"
#include "wakesweep/model/simulation.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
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

// The vortex count of a record, sample by sample.
struct Count final : Observer {
    std::vector<double> t;
    std::vector<std::int64_t> n;
    void history(const HistorySample& s) override {
        t.push_back(s.time), n.push_back(s.n_vortices);
    }
    void wake(const WakeSnapshot&) override {}
    std::int64_t at(double time) const {
        for (std::size_t k = 0; k < t.size(); ++k)
            if (t[k] >= time - 1e-9) return n[k];
        return n.back();
    }
};

CaseSpec seed_case(double u, double far_distance, int skip = FarWakeSpec{}.skip,
                   int max_vortices = 0) {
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
    c.solver.far_wake.skip = skip;
    c.solver.far_wake.max_vortices = max_vortices;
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
    spec.distance = 5.0, spec.spacing = 0.1, spec.skip = 0; // neighbours only (the first method)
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

namespace {
// A two-row vortex street with mixed signs, index 0 oldest (furthest downstream), 0.02 chords
// apart: the circulation changes sign every half_wave chords (a wake shed by an oscillating
// section) and each sign sits in its own row (z offset by its sign), with a weak vortex of the
// opposite sign sprinkled in every 7th place, so that same-sign vortices are separated by
// opposite ones at every scale.
void street(std::size_t n, double x0, double half_wave, std::vector<double>& x,
            std::vector<double>& z, std::vector<double>& g) {
    x.resize(n), z.resize(n), g.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
        x[j] = x0 - 0.02 * static_cast<double>(j);
        g[j] = 1e-3 * std::cos(k_pi * x[j] / half_wave) *
               (1.0 + 0.1 * std::cos(static_cast<double>(j)));
        if (j % 7 == 3) g[j] = -0.05 * g[j];
        z[j] = 0.1 * std::sin(0.3 * x[j]) + (g[j] >= 0.0 ? 0.15 : -0.15);
    }
}
struct Moments {
    double G = 0, Gx = 0, Gz = 0, absG = 0, absGr = 0;
};
Moments moments(const std::vector<double>& x, const std::vector<double>& z,
                const std::vector<double>& g, std::size_t n) {
    Moments m;
    for (std::size_t j = 0; j < n; ++j) {
        m.G += g[j], m.Gx += g[j] * x[j], m.Gz += g[j] * z[j], m.absG += std::abs(g[j]);
        m.absGr += std::abs(g[j]) * std::hypot(x[j], z[j]);
    }
    return m;
}

// Sum G and sum G z kept to 1e-14 of sum |G| and sum |G| |z| (exact conservation, a few ulps per
// merge).
void check_moments_kept(const Moments& a, const Moments& b) {
    CHECK(std::abs(b.G - a.G) <= 1e-14 * a.absG);
    CHECK(std::abs(b.Gx - a.Gx) <= 1e-14 * a.absGr);
    CHECK(std::abs(b.Gz - a.Gz) <= 1e-14 * a.absGr);
}
} // namespace

// The default method (skip > 0): a vortex merges with the nearest earlier vortex of its sign
// over up to `skip` vortices of the opposite sign, so that the rows of an oscillating wake merge
// within each row. Each merge is a convex combination of two same-sign vortices, so every
// amalgamation keeps sum G (Kelvin) and sum G z to round-off (reference: exact conservation,
// tolerance 1e-14 of sum |G| and sum |G| |z|, a few ulps per merge), and the count of the wake
// beyond the distance is bounded: it no longer grows with one vortex per sign change.
TEST_CASE("far-wake amalgamation over opposite signs: moments kept, count bounded", "[far_wake]") {
    FarWakeSpec spec;
    spec.distance = 5.0, spec.spacing = 0.1, spec.skip = 2;
    REQUIRE(FarWakeSpec{}.skip == 2); // the default (docs/case-config.md)
    SECTION("every amalgamation keeps sum G and sum G z of a mixed-sign street") {
        std::vector<double> x, z, g;
        street(3000, 60.5, 1.0, x, z, g);
        std::size_t m = x.size();
        const std::size_t n0 = m;
        for (int pass = 0; pass < 50; ++pass) {
            const Moments a = moments(x, z, g, m);
            m = amalgamate_far_wake(x.data(), z.data(), g.data(), m, {0.5, 0.0}, {1.0, 0.0}, 1.0,
                                    spec);
            const Moments b = moments(x, z, g, m);
            check_moments_kept(a, b);
        }
        INFO("vortices " << n0 << " -> " << m);
        CHECK(m < n0 / 4);
        // merged vortices stay of one sign: nothing of opposite signs was combined
        std::size_t pos = 0, neg = 0;
        for (std::size_t j = 0; j < m; ++j) (g[j] >= 0.0 ? pos : neg) += 1;
        CHECK(pos > 0);
        CHECK(neg > 0);
    }
    SECTION("the count of an oscillating wake stops growing with its length") {
        std::size_t kept[2][2]; // [skip 0, skip 2][60, 240 chords]
        for (int method = 0; method < 2; ++method)
            for (int k = 0; k < 2; ++k) {
                FarWakeSpec sp = spec;
                sp.skip = method == 0 ? 0 : 2;
                std::vector<double> x, z, g;
                street(k == 0 ? 3000 : 12000, k == 0 ? 60.5 : 240.5, 1.0, x, z, g);
                std::size_t m = x.size();
                for (int pass = 0; pass < 50; ++pass)
                    m = amalgamate_far_wake(x.data(), z.data(), g.data(), m, {0.5, 0.0}, {1.0, 0.0},
                                            1.0, sp);
                kept[method][k] = m;
            }
        INFO("skip 0: " << kept[0][0] << " / " << kept[0][1] << ", skip 2: " << kept[1][0] << " / "
                        << kept[1][1] << " vortices at 60 / 240 chords");
        // neighbours only: at least one more vortex per sign change (180 more changes)
        CHECK(kept[0][1] > kept[0][0] + 180);
        // over opposite signs: beyond s(xi) > 2 half-waves (xi > 22 chords) each row merges
        // on its own, about 2 * spacing^-1 D^2 / xi more vortices in all however long the wake
        CHECK(kept[1][1] <= kept[1][0] + 10);
    }
}

// The same bound in a simulation (reference: the count of the neighbours-only method, which
// grows by about two vortices per cycle of the motion, 3.6 Hz near flutter): at 23 m/s the
// default method keeps at 6 s at most 10 vortices more than at 3 s, neighbours only more than
// 15 (measured: see docs/numerics.md).
TEST_CASE("far wake: the vortex count of an oscillating aeroelastic record stays bounded",
          "[validation][far_wake]") {
    std::int64_t grew[2];
    for (const int skip : {0, 2}) {
        CaseSpec c = seed_case(23.0, 5.0, skip);
        c.solver.t_end = 6.0, c.solver.kernel = KernelKind::direct;
        Count count;
        Simulation(c).run(count);
        INFO("skip " << skip << ": " << count.at(3.0) << " vortices at 3 s, " << count.at(6.0)
                     << " at 6 s");
        REQUIRE(count.t.back() > 5.99);
        grew[skip == 0 ? 0 : 1] = count.at(6.0) - count.at(3.0);
        CHECK(count.at(6.0) < 250);
    }
    CHECK(grew[0] > 15);
    CHECK(grew[1] <= 10);
}

// The vortex budget (max_vortices > 0, far_wake.hpp): the same 1-s records as the first test
// with the long-record setting of docs/numerics.md (distance 3, 160 vortices beyond it; 20-s
// records against the full wake there: loads within 3.4e-5 RMS). Tolerances from the issue as
// above (measured here: see the INFO line); Kelvin to round-off.
TEST_CASE("far wake with a vortex budget: loads and decay rate of the full wake, Kelvin",
          "[validation][far_wake]") {
    for (const double u : {20.0, 25.0}) {
        Record full, far;
        Simulation(seed_case(u, 0.0)).run(full);
        Simulation(seed_case(u, 3.0, 2, 160)).run(far);
        INFO("u = " << u << " m/s, vortices " << full.n_vortices << " -> " << far.n_vortices
                    << ", RMS error Fn " << rms_ratio(full.Fn, far.Fn) << ", M "
                    << rms_ratio(full.M, far.M));
        REQUIRE(far.t.size() == full.t.size());
        CHECK(far.n_vortices < full.n_vortices / 2);
        CHECK(rms_ratio(full.Fn, far.Fn) < 1e-3);
        CHECK(rms_ratio(full.M, far.M) < 1e-3);
        // and within 1e-5 (measured 2.6e-7 and 6.2e-7): a regression in the merge choice shows
        // long before the tolerance is reached
        CHECK(rms_ratio(full.Fn, far.Fn) < 1e-5);
        CHECK(rms_ratio(full.M, far.M) < 1e-5);
        CHECK(std::abs(growth_rate(full) - growth_rate(far)) < 0.005);
        CHECK(std::abs(far.Gamma_b + far.wake_sum) <= 1e-13 * far.wake_abs);
    }
}

// The budget's amalgamation: every pass keeps sum G and sum G z of a mixed-sign street to
// round-off (exact conservation, 1e-14 of sum |G| and sum |G| |z|) and merges no opposite
// signs; after one pass at most M vortices are left beyond the distance; and the pair merged
// first is the one of least far-field change e = |G_a G_b / (G_a + G_b)| |d|^2 / r^3 (three
// equal pairs at 10, 20 and 40 chords: the farthest goes).
TEST_CASE("far-wake budget: moments kept, at most M beyond the distance, least change first",
          "[far_wake]") {
    FarWakeSpec spec;
    spec.distance = 3.0, spec.skip = 2, spec.max_vortices = 160;
    auto beyond = [&](const std::vector<double>& x, std::size_t m) {
        std::size_t k = 0;
        for (std::size_t j = 0; j < m; ++j) k += x[j] - 0.5 > spec.distance ? 1 : 0;
        return k;
    };
    SECTION("a mixed-sign street") {
        std::vector<double> x, z, g;
        street(3000, 60.5, 1.0, x, z, g);
        std::size_t m = x.size();
        for (int pass = 0; pass < 3; ++pass) {
            const Moments a = moments(x, z, g, m);
            std::size_t pos = 0;
            for (std::size_t j = 0; j < m; ++j) pos += g[j] >= 0.0 ? 1 : 0;
            m = amalgamate_far_wake(x.data(), z.data(), g.data(), m, {0.5, 0.0}, {1.0, 0.0}, 1.0,
                                    spec);
            const Moments b = moments(x, z, g, m);
            check_moments_kept(a, b);
            CHECK(beyond(x, m) == 160);
            // a merge of one sign only: both signs keep vortices, none changed sign
            std::size_t pos_after = 0;
            for (std::size_t j = 0; j < m; ++j) pos_after += g[j] >= 0.0 ? 1 : 0;
            CHECK(pos_after > 0);
            CHECK(pos_after < m);
            CHECK(pos_after <= pos);
        }
    }
    SECTION("the least change goes first") {
        // oldest first, one sign: pairs 0.5 chords apart at 40 chords (e = G/2 0.25 / 40^3 =
        // 3.9e-6 G), 0.4 apart at 20 (2e-5 G) and 0.1 apart at 10 (1e-5 G): the far pair goes,
        // though it is the widest (a 1/r weight would take the pair at 10 chords, none at all
        // the closest pair, also at 10)
        std::vector<double> x = {40.75, 40.25, 20.7, 20.3, 10.55, 10.45};
        std::vector<double> z(6, 0.0), g(6, 1e-3);
        spec.max_vortices = 5;
        const std::size_t m =
            amalgamate_far_wake(x.data(), z.data(), g.data(), 6, {0.5, 0.0}, {1.0, 0.0}, 1.0, spec);
        REQUIRE(m == 5);
        CHECK(x[0] == Approx(40.5).margin(1e-12)); // the pair at 40 chords, merged
        CHECK(g[0] == Approx(2e-3).margin(1e-18));
        CHECK(x[1] == 20.7);
        CHECK(x[4] == 10.45);
    }
}

// A record with the budget keeps a constant count once the wake is M steps past the distance
// (reference: the spacing law's count, which still grows after its fill, docs/numerics.md):
// 23 m/s, 6 s, distance 3, 160 vortices: from 1 s on the count varies by at most 2 (the
// near part's count changes with the local convection speed).
TEST_CASE("far wake with a vortex budget: the count is constant after the fill",
          "[validation][far_wake]") {
    CaseSpec c = seed_case(23.0, 3.0, 2, 160);
    c.solver.t_end = 6.0, c.solver.kernel = KernelKind::direct;
    Count count;
    Simulation(c).run(count);
    REQUIRE(count.t.back() > 5.99);
    std::int64_t lo = count.n.back(), hi = lo;
    for (std::size_t k = 0; k < count.t.size(); ++k)
        if (count.t[k] >= 1.0) lo = std::min(lo, count.n[k]), hi = std::max(hi, count.n[k]);
    // near part: 3 chords / (23 m/s x 2 ms) = 65 vortices
    INFO("vortices from 1 s: " << lo << " ... " << hi);
    CHECK(hi - lo <= 2);
    CHECK(hi <= 65 + 160 + 2);
    CHECK(lo >= 65 + 160 - 2);
}
