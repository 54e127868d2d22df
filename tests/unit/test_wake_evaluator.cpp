// WakeEvaluator's per-vortex loops (circle positions, local and convection velocities, zeta
// rates, the coefficients of Eq. 23, the Kutta sums), which form every quotient from three
// divisions per vortex and run per ISA (kernel_targets.hpp), against a test oracle written
// directly from the formulas with std::complex divisions: ConformalMap::to_circle,
// dw_body, the Routh factor x''/x', 1/x'(zeta), and the coefficient sums of docs/model.md
// term by term, with the Cauchy sums summed here pair by pair. Reference: the formulas
// themselves (paper Eqs. 11-14, 19, 23); tolerance 1e-12 relative to the largest term of
// each quantity (the loops differ from the oracle only by rounding: about 1e-15). Run again
// with each lower ISA forced (tests/CMakeLists.txt).
#include "wakesweep/model/aerodynamics.hpp"

#include "support/random_plate.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {

const cplx k_2pi_i(0.0, 2.0 * k_pi);

struct Oracle {
    std::vector<cplx> zeta, local, velocity, zeta_rate;
    WakeCoefficients coef;
    double kutta_sum = 0, kutta_rate = 0;
    double scale_u = 0, scale_zd = 0; // largest |local velocity|, |zeta rate|
};

// n vortices, the last `held` of them held at given circle points.
struct Wake {
    FlowParams flow;
    PlateKinematics kin;
    std::vector<double> x, z, g;
    std::vector<cplx> fixed;
    std::size_t held = 0;
};

Wake random_wake(unsigned seed, std::size_t n, std::size_t held) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Wake w;
    wakesweep::test::random_plate(rng, 0.25, w.flow, w.kin);
    const ConformalMap map = w.kin.map(w.flow);
    w.held = held;
    for (std::size_t j = 0; j < n; ++j) {
        // near the plate (|zeta| 1.02 R) out to the far wake (30 R), both faces
        const cplx zeta =
            std::polar(w.flow.R * (1.02 + 29.0 * std::pow(std::abs(u(rng)), 3)), 3.14 * u(rng));
        const cplx p = map.to_physical(zeta);
        if (j + held >= n) w.fixed.push_back(zeta);
        w.x.push_back(p.real()), w.z.push_back(p.imag()), w.g.push_back(u(rng));
    }
    return w;
}

Oracle oracle(const Wake& w, bool flat, bool local_velocities) {
    const FlowParams& f = w.flow;
    const PlateKinematics& k = w.kin;
    const ConformalMap map = k.map(f);
    const std::size_t n = w.x.size(), nm = n - w.held;
    const double R = f.R;
    Oracle o;
    for (std::size_t j = 0; j < n; ++j)
        o.zeta.push_back(j < nm ? map.to_circle(cplx(w.x[j], w.z[j])) : w.fixed[j - nm]);
    std::vector<cplx> img(n);
    for (std::size_t j = 0; j < n; ++j) img[j] = R * R / std::conj(o.zeta[j]);
    const cplx u_free = f.u_inf * std::polar(1.0, f.beta);
    for (std::size_t j = 0; j < n; ++j) {
        cplx u = u_free;
        if (local_velocities || j >= nm) {
            cplx K(0, 0);
            for (std::size_t m = 0; m < n; ++m) {
                if (m != j) K += w.g[m] / (o.zeta[j] - o.zeta[m]);
                K -= w.g[m] / (o.zeta[j] - img[m]);
            }
            const cplx wt = dw_body(f, k, o.zeta[j]) + K / k_2pi_i;
            const cplx routh = w.g[j] / (2.0 * k_2pi_i) * ConformalMap::d2x_over_dx(o.zeta[j], R);
            u = std::conj((wt - routh) / map.dx_dzeta(o.zeta[j]));
        }
        o.local.push_back(u);
        const cplx xd =
            j >= nm ? map.point_velocity(o.zeta[j], k.H_dot, k.alpha_dot) : (flat ? u_free : u);
        o.velocity.push_back(xd);
        o.zeta_rate.push_back(j < nm ? map.zeta_rate(o.zeta[j], xd, k.H_dot, k.alpha_dot)
                                     : cplx(0, 0));
        o.scale_u = std::max(o.scale_u, std::abs(u));
        o.scale_zd = std::max(o.scale_zd, std::abs(o.zeta_rate.back()));
    }
    WakeCoefficients& c = o.coef;
    const cplx Rc(R, 0.0);
    double gsum = 0;
    cplx te(0, 0), le(0, 0);
    for (std::size_t j = 0; j < n; ++j) {
        const double g = w.g[j];
        const cplx z = o.zeta[j], zd = o.zeta_rate[j], zc = std::conj(z);
        cplx T(0, 0); // sum_k G_k / (z_k - R^2 / conj z_j)
        for (std::size_t m = 0; m < n; ++m) T += w.g[m] / (o.zeta[m] - img[j]);
        gsum += g;
        c.a1 += R * g / z;
        c.a2 += R * R * g / (z * z);
        c.a1_dot -= R * g * zd / (z * z);
        c.a2_dot -= 2.0 * R * R * g * zd / (z * z * z);
        c.b_minus += R * g / (z + Rc);
        c.b_plus += R * g / (z - Rc);
        c.c_minus += 2.0 * R * R * g / (zc + Rc) * T;
        c.c_plus += 2.0 * R * R * g / (zc - Rc) * T;
        c.d += 2.0 * R * R * g / zc * T;
        te += g * (1.0 / (Rc - z) - 1.0 / (Rc - img[j]));
        le += g * (1.0 / (-Rc - z) - 1.0 / (-Rc - img[j]));
        if (j < nm) {
            o.kutta_sum += g * kutta_kappa(z, R);
            o.kutta_rate += g * kutta_kappa_rate(z, zd, R);
        }
    }
    c.Gamma_b = f.Gamma_b0 - gsum;
    c.dw_te = dw_body(f, k, Rc) + te / k_2pi_i;
    c.dw_le = dw_body(f, k, -Rc) + le / k_2pi_i;
    return o;
}

// |a - b| relative to a scale, for the CHECKs below.
double rel(cplx a, cplx b, double scale) {
    return std::abs(a - b) / std::max(scale, 1e-300);
}

} // namespace

TEST_CASE("wake evaluator: velocities, zeta rates, coefficients and Kutta sums equal the "
          "direct formulas",
          "[wake_eval]") {
    // 1 ... 37 vortices: every remainder of the vector loops (2, 4 and 8 lanes)
    const std::size_t n = GENERATE(1, 2, 3, 5, 8, 9, 16, 17, 37);
    const std::size_t held = GENERATE(0, 1);
    const bool flat = GENERATE(false, true);
    const bool local_velocities = GENERATE(true, false); // false: the sum at the held ones only
    if (held >= n) return;
    Wake w = random_wake(static_cast<unsigned>(100 * n + 10 * held + (flat ? 1 : 0)), n, held);
    const Oracle o = oracle(w, flat, local_velocities);

    WakeEvaluator eval;
    WakeEvaluator::Input in{};
    in.x = w.x.data(), in.z = w.z.data(), in.gamma = w.g.data();
    in.n = n, in.n_moving = n - held, in.fixed_zeta = w.fixed.empty() ? nullptr : w.fixed.data();
    in.flat_wake = flat;
    in.local_velocities = local_velocities;
    in.kernel.kind = KernelKind::direct;
    in.kernel.threads = 1;
    const double W = eval.locate(w.flow, w.kin, in, n - held);
    eval.finish(w.flow, w.kin, in);

    const double tol = 1e-12;
    double zscale = 0;
    for (const cplx& z : o.zeta) zscale = std::max(zscale, std::abs(z));
    for (std::size_t j = 0; j < n; ++j) {
        INFO("vortex " << j << " of " << n);
        CHECK(rel(eval.zeta(j), o.zeta[j], zscale) < tol);
        CHECK(rel(eval.local_velocity(j), o.local[j], o.scale_u) < tol);
        CHECK(rel(eval.velocity(j), o.velocity[j], o.scale_u + std::abs(o.velocity[j])) < tol);
        CHECK(rel(eval.zeta_rate(j), o.zeta_rate[j], o.scale_zd + 1e-300) < tol);
    }
    const WakeCoefficients& c = eval.coefficients();
    const WakeCoefficients& r = o.coef;
    double gscale = 0;
    for (double g : w.g) gscale += std::abs(g);
    // each coefficient relative to the oracle's magnitude (or its terms' scale when it cancels)
    auto close = [&](cplx a, cplx b, double scale) { return rel(a, b, scale) < tol; };
    const double R = w.flow.R;
    CHECK(close(c.a1, r.a1, gscale));
    CHECK(close(c.a2, r.a2, gscale));
    CHECK(close(c.a1_dot, r.a1_dot, gscale * (o.scale_zd / R + 1.0)));
    CHECK(close(c.a2_dot, r.a2_dot, gscale * (o.scale_zd / R + 1.0)));
    CHECK(close(c.b_minus, r.b_minus, std::abs(r.b_minus) + gscale));
    CHECK(close(c.b_plus, r.b_plus, std::abs(r.b_plus) + gscale));
    CHECK(close(c.c_minus, r.c_minus, std::abs(r.c_minus) + gscale * gscale));
    CHECK(close(c.c_plus, r.c_plus, std::abs(r.c_plus) + gscale * gscale));
    CHECK(close(c.d, r.d, std::abs(r.d) + gscale * gscale));
    CHECK(c.Gamma_b == Approx(r.Gamma_b).margin(tol * (gscale + 1.0)));
    CHECK(close(c.dw_te, r.dw_te, std::abs(r.dw_te) + gscale + w.flow.u_inf));
    CHECK(close(c.dw_le, r.dw_le, std::abs(r.dw_le) + gscale + w.flow.u_inf));
    CHECK(W == Approx(o.kutta_sum).margin(tol * std::max(1.0, std::abs(o.kutta_sum)) * gscale));
    CHECK(eval.kutta_rate_sum(w.g.data(), n - held, w.flow.R) ==
          Approx(o.kutta_rate).margin(tol * (std::abs(o.kutta_rate) + gscale * o.scale_zd / R)));
}
