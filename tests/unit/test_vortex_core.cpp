// The Lamb-Oseen core correction of WakeEvaluator (cell list, aerodynamics.cpp) against the
// all-pairs formula it replaces, conj(du_j) = -sum_k Gamma_k exp(-|d|^2/r_c^2) / (2 pi i d),
// d = x_j - x_k (docs/model.md): the difference of the local velocities with and without the
// core equals it to 1e-13 relative to sum_k |Gamma_k| / (2 pi |d|) over the pairs inside the
// cut, and the core no longer changes which kernel runs (the FMM path gives the same).
#include "wakesweep/model/aerodynamics.hpp"
#include "wakesweep/model/wake_sums.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {

struct Sheet {
    std::vector<double> x, z, gamma;
};

// n vortices on a sheet behind the plate that rolls up near its start: spacing ds [m],
// roll-up wavenumber k [1/m], small random offsets and strengths from seed.
Sheet rolled_sheet(std::size_t n, double ds, double k, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Sheet w{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
    for (std::size_t j = 0; j < n; ++j) {
        const double s = ds * static_cast<double>(j);
        w.x[j] = 0.55 + s + 0.05 * std::cos(k * s) * std::exp(-s);
        w.z[j] = 0.05 * std::sin(k * s) * std::exp(-s) + 0.002 * u(rng);
        w.gamma[j] = 0.01 * u(rng);
    }
    return w;
}

} // namespace

TEST_CASE("vortex core correction equals the all-pairs sum", "[core]") {
    FlowParams flow;
    flow.u_inf = 10.0;
    PlateKinematics kin;
    kin.alpha = 0.05;
    const std::size_t n = 1500;
    const auto [x, z, g] = rolled_sheet(n, 0.004, 40.0, 4); // dense roll-up, 4 mm spacing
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

// Issue 11: a core is a near-field correction and must not bypass the FMM. With a loose FMM
// tolerance (1e-4) the FMM's velocities differ from the direct sum's by its truncation error,
// so a core case that fell back to the direct sum would give the direct sum's bits: the test
// requires the fmm case with a core to differ from the direct case with a core (by more than
// 1e-12 of the largest velocity, far above round-off) and to equal the fmm case without a
// core plus the correction (to 1e-13, as above), and `auto` to give the bits of the kernel
// that wake_fmm_preferred(n) names, with or without a core.
TEST_CASE("a vortex core keeps the FMM for the long-range sum", "[core][fmm]") {
    FlowParams flow;
    flow.u_inf = 10.0;
    PlateKinematics kin;
    kin.alpha = 0.05;
    const std::size_t n = 3000;
    const auto [x, z, g] = rolled_sheet(n, 0.003, 30.0, 7);
    const double rc = 0.01;
    // Local velocities of the wake with the given kernel, core and FMM tolerance.
    auto run = [&](KernelKind kind, double core, double tolerance) {
        WakeEvaluator ev(n);
        WakeEvaluator::Input in{};
        in.x = x.data(), in.z = z.data(), in.gamma = g.data();
        in.n = n, in.n_moving = n;
        in.kernel.kind = kind;
        in.kernel.threads = 1;
        in.kernel.fmm_tolerance = tolerance;
        in.vortex_core = core;
        ev.evaluate(flow, kin, in);
        std::vector<std::complex<double>> v(n);
        for (std::size_t j = 0; j < n; ++j) v[j] = ev.local_velocity(j);
        return v;
    };
    const auto fmm_core = run(KernelKind::fmm, rc, 1e-4);
    const auto fmm_point = run(KernelKind::fmm, 0.0, 1e-4);
    const auto direct_core = run(KernelKind::direct, rc, 1e-4);
    const auto direct_point = run(KernelKind::direct, 0.0, 1e-4);
    double diff = 0, vmax = 0, corr_err = 0;
    for (std::size_t j = 0; j < n; ++j) {
        diff = std::max(diff, std::abs(fmm_core[j] - direct_core[j]));
        vmax = std::max(vmax, std::abs(direct_core[j]));
        // the same correction on both kernels
        corr_err = std::max(
            corr_err, std::abs((fmm_core[j] - fmm_point[j]) - (direct_core[j] - direct_point[j])));
    }
    INFO("fmm - direct with a core: " << diff << ", largest velocity " << vmax);
    CHECK(diff > 1e-12 * vmax);
    CHECK(corr_err <= 1e-13 * vmax);

    // auto with the default tolerance: the kernel wake_fmm_preferred names, core or not.
    const KernelKind named = wake_fmm_preferred(n) ? KernelKind::fmm : KernelKind::direct;
    CHECK(run(KernelKind::automatic, rc, 1e-10) == run(named, rc, 1e-10));
    CHECK(run(KernelKind::automatic, 0.0, 1e-10) == run(named, 0.0, 1e-10));
}
