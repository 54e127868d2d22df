// Validation of the gust model (issue 13, docs/model.md "Gusts") against the exact linear
// references built into the model layer (sears.hpp): Kussner's function for a sharp-edged
// gust and Sears' function for harmonic gusts, both on a fixed plate at zero incidence.
#include "support/collect.hpp"
#include "wakesweep/model/linear_gust.hpp"
#include "wakesweep/model/sears.hpp"

#include <catch2/catch.hpp>

#include <cmath>

using namespace wakesweep;
using namespace wakesweep::model;
using testing::Collector;

namespace {

// Fixed plate, l = 1 m, u = 20 m/s (s = 2ut/l = 40 t), gust w0 = 0.01 u, front at the leading
// edge at t = 0 (gust.front = l/2 upstream of the midchord).
CaseSpec gust_case(GustType type, double length, double dt, double s_end, WakeModel wake) {
    CaseSpec c;
    c.flow.u_inf = 20.0, c.flow.rho = 1.225, c.section.chord = 1.0;
    c.solver.dt = dt, c.solver.t_end = s_end / 40.0, c.solver.wake = wake;
    c.output.wake_every = 0;
    c.gust.type = type, c.gust.amplitude = 0.2, c.gust.length = length, c.gust.front = 0.5;
    return c;
}

const HistorySample& row_at(const Collector& c, double t) {
    const HistorySample* best = &c.rows.front();
    for (const auto& r : c.rows)
        if (std::abs(r.time - t) < std::abs(best->time - t)) best = &r;
    return *best;
}

} // namespace

TEST_CASE("Kussner's function and its reference values", "[validation][gust][kussner]") {
    // Reference: exact Kussner function, table of references.md (three independent
    // derivations agreeing to 1e-14). Tolerance 5e-6 absolute (the table has six digits;
    // measured 1.1e-6 at most).
    const double s[] = {0.25, 0.5, 1, 2, 4, 5, 10, 20, 50};
    const double psi[] = {0.220531, 0.305814, 0.416695, 0.550814, 0.694537,
                          0.738830, 0.856137, 0.931190, 0.975968};
    for (int i = 0; i < 9; ++i) CHECK(std::abs(kussner_psi(s[i]) - psi[i]) < 5e-6);
    // Sears' function: |S(0.3)| = 0.6360, |S(1.5)| = 0.3219 (references.md), 5e-5.
    CHECK(std::abs(std::abs(sears_s(0.3)) - 0.6360) < 5e-5);
    CHECK(std::abs(std::abs(sears_s(1.5)) - 0.3219) < 5e-5);
}

TEST_CASE("Kussner: sharp-edged gust on a fixed plate, flat and free wake",
          "[validation][gust][kussner]") {
    // Reference: Kussner's function psi(s), lift = pi rho l u w0 psi(s) (sears.hpp), and its
    // start sqrt(2s)/pi. Gust w0/u = 0.01, u dt / l = 0.01. Tolerance 2 % for s >= 0.5 (issue
    // 13; measured <= 0.15 % flat, the same free), 2 % against sqrt(2s)/pi at s = 0.1 and 0.2
    // (measured 1.0 % and 1.6 %: the start formula's own error, psi itself is met to 0.1 %).
    for (WakeModel wake : {WakeModel::flat, WakeModel::free}) {
        const CaseSpec c = gust_case(GustType::sharp_edged, 10.0, 5e-4, 12.0, wake);
        const Collector out = testing::run(c);
        const double ref = c.flow.rho * k_pi * 1.0 * 20.0 * 0.2;
        for (double s : {0.5, 1.0, 2.0, 4.0, 10.0}) {
            const double ratio = row_at(out, s / 40.0).Fn / ref, psi = kussner_psi(s);
            INFO((wake == WakeModel::flat ? "flat" : "free")
                 << " s = " << s << ": " << ratio << " vs Kussner " << psi);
            CHECK(std::abs(ratio / psi - 1.0) < 0.02);
        }
        for (double s : {0.1, 0.2}) {
            const double ratio = row_at(out, s / 40.0).Fn / ref, start = std::sqrt(2.0 * s) / k_pi;
            INFO("s = " << s << ": " << ratio << " vs sqrt(2s)/pi " << start);
            CHECK(std::abs(ratio / start - 1.0) < 0.02);
            CHECK(std::abs(ratio / kussner_psi(s) - 1.0) < 0.01);
        }
    }
}

TEST_CASE("Sears: harmonic gusts on a fixed plate", "[validation][gust][sears]") {
    // Reference: Sears' function referenced to the midchord, S(k) = [J0 - i J1] C + i J1
    // (sears.hpp): the phase is that of the lift relative to the gust velocity at the midchord
    // (the stored gust_velocity); the leading-edge convention differs by e^{-ik}. k = pi l / L.
    // Flat wake, far wake amalgamated beyond 5 chords, lift and gust_velocity fitted by
    // c + Re(Y e^{i omega t}) over the window (after the start transient). Tolerance: amplitude
    // 3 %, phase 3 deg (issue 13); measured 0.1-0.8 % and <= 0.42 deg.
    struct Point {
        double k, dt, s0, s1;
    };
    const Point pts[] = {
        {0.1, 4e-3, 40, 170}, {0.5, 1e-3, 15, 40}, {1.0, 1e-3, 12, 25}, {2.0, 5e-4, 10, 22}};
    for (const Point& p : pts) {
        CaseSpec c = gust_case(GustType::harmonic, k_pi / p.k, p.dt, p.s1, WakeModel::flat);
        c.solver.far_wake.distance = 5.0;
        const Collector out = testing::run(c);
        std::vector<double> t, f, g;
        for (const auto& r : out.rows)
            if (r.time * 40.0 >= p.s0)
                t.push_back(r.time), f.push_back(r.Fn), g.push_back(r.gust_velocity);
        const double w = 2.0 * 20.0 * p.k;
        const std::complex<double> S = testing::harmonic_fit(t, f, w) /
                                       (c.flow.rho * k_pi * 20.0 * testing::harmonic_fit(t, g, w));
        const std::complex<double> Se = sears_s(p.k);
        const double phase_deg = std::arg(S / Se) * 180.0 / k_pi;
        INFO("k = " << p.k << ": |S| " << std::abs(S) << " vs " << std::abs(Se) << ", phase error "
                    << phase_deg << " deg");
        CHECK(std::abs(std::abs(S) / std::abs(Se) - 1.0) < 0.03);
        CHECK(std::abs(phase_deg) < 3.0);
    }
}

TEST_CASE("1-cos gusts on the aeroelastic section against the linear Duhamel response",
          "[validation][gust][aeroelastic]") {
    // Reference: the built-in linear response (linear_gust.hpp: Theodorsen's aerodynamics in
    // the time domain by Duhamel integrals of the exact Wagner and Kussner functions). Seed
    // section (sigma 0.1, mu 0.05, 2.5/5 Hz), plunge and pitch free, u = 10 m/s, at rest at
    // alpha_e = 0, 1-cos gust w0/u = 0.01 at L/l = 2, 5, 10, free wake (far wake beyond 5
    // chords). Tolerance 2 % on peak |Fn| and peak |Hz| (issue 13); measured +0.14 to +0.32 %.
    for (double L : {2.0, 5.0, 10.0}) {
        CaseSpec c;
        c.flow.u_inf = 10.0, c.section.chord = 1.0;
        c.motion.type = MotionType::aeroelastic, c.motion.free.x = false;
        c.section.equilibrium.alpha_deg = 0.0;
        c.solver.dt = 2e-3, c.solver.t_end = L / 10.0 + 1.0, c.solver.far_wake.distance = 5.0;
        c.output.wake_every = 0;
        c.gust.type = GustType::one_minus_cosine, c.gust.amplitude = 0.1, c.gust.length = L;
        c.gust.front = 0.5;
        const LinearGustResponse lin = linear_gust_response(c);
        const Collector out = testing::run(c);
        double peak_F = 0, peak_H = 0;
        for (const auto& r : out.rows)
            peak_F = std::max(peak_F, std::abs(r.Fn)), peak_H = std::max(peak_H, std::abs(r.Hz));
        INFO("L/l = " << L << ": peak Fn " << peak_F << " vs " << lin.peak_lift << ", peak Hz "
                      << peak_H << " vs " << lin.peak_Hz);
        CHECK(std::abs(peak_F / lin.peak_lift - 1.0) < 0.02);
        CHECK(std::abs(peak_H / lin.peak_Hz - 1.0) < 0.02);
    }
}
