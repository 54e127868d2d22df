// The Lamb-Oseen core correction of WakeEvaluator (cell list, aerodynamics.cpp) against the
// all-pairs formula it replaces, conj(du_j) = -sum_k Gamma_k exp(-|d|^2/r_c^2) / (2 pi i d),
// d = x_j - x_k (docs/model.md): the difference of the local velocities with and without the
// core equals it to 1e-13 relative to sum_k |Gamma_k| / (2 pi |d|) over the pairs inside the
// cut, and the core no longer changes which kernel runs (the FMM path gives the same).
#include "wakesweep/model/aerodynamics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

using namespace wakesweep::model;

TEST_CASE("vortex core correction equals the all-pairs sum", "[core]") {
    FlowParams flow;
    flow.u_inf = 10.0;
    PlateKinematics kin;
    kin.alpha = 0.05;
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const std::size_t n = 1500;
    std::vector<double> x(n), z(n), g(n);
    for (std::size_t j = 0; j < n; ++j) { // a sheet with a dense roll-up, 4 mm spacing
        const double s = 0.004 * static_cast<double>(j);
        x[j] = 0.55 + s + 0.05 * std::cos(40 * s) * std::exp(-s);
        z[j] = 0.05 * std::sin(40 * s) * std::exp(-s) + 0.002 * u(rng);
        g[j] = 0.01 * u(rng);
    }
    const double rc = 0.01, rc2 = rc * rc, cut2 = 37.0 * rc2;
    for (const KernelKind kind : {KernelKind::direct, KernelKind::fmm}) {
        WakeEvaluator a(n), b(n);
        WakeEvaluator::Input in{};
        in.x = x.data(), in.z = z.data(), in.gamma = g.data();
        in.n = n, in.n_moving = n;
        in.kernel.kind = kind;
        a.evaluate(flow, kin, in);
        in.vortex_core = rc;
        b.evaluate(flow, kin, in);
        for (std::size_t j = 0; j < n; ++j) {
            std::complex<double> corr(0, 0);
            double scale = 0;
            for (std::size_t k = 0; k < n; ++k) {
                const std::complex<double> d(x[j] - x[k], z[j] - z[k]);
                const double r2 = std::norm(d);
                if (r2 == 0.0 || r2 > cut2) continue;
                corr -= g[k] * std::exp(-r2 / rc2) / (std::complex<double>(0, 2 * k_pi) * d);
                scale += std::abs(g[k]) / (2 * k_pi * std::sqrt(r2));
            }
            const std::complex<double> du = b.local_velocity(j) - a.local_velocity(j);
            INFO("vortex " << j);
            REQUIRE(std::abs(du - std::conj(corr)) <= 1e-13 * scale + 1e-15);
        }
    }
}
