// A single point vortex near a fixed flat plate in still fluid (no shedding): it must move
// along a level curve of its Kirchhoff-Routh function (Lin 1941; Routh's rule for the
// conformal map, Saffman, Vortex Dynamics, 1992, Sec. 3.7). With the exterior Dirichlet
// Green's function of the circle, G = -log|z - z0|/2pi + log|z - R^2/conj z0|/2pi +
// log(|z0|/R)/2pi (zero total circulation: Gamma_b0 = 0), the Robin function of the plate's
// exterior is (log|z0 - R^2/conj z0| + log|z0| + log|x'(z0)|)/2pi + const, so
//     W(zeta0) = (|zeta0|^2 - R^2) |x'(zeta0)|   is constant along the path.
// This tests the Routh
// correction of the self-induced velocity in the mapped plane; without it the vortex drifts
// off the level curve. The same problem measures the order of the time integration (RK4).
#include "wakesweep/model/aerodynamics.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

using namespace wakesweep::model;

namespace {

struct VortexPath {
    FlowParams flow;
    PlateKinematics kin;
    double gamma = 1.0;
    bool routh = true;

    cplx velocity(cplx x) const {
        WakeEvaluator ev(1);
        WakeEvaluator::Input in{};
        double xr = x.real(), xi = x.imag(), g = gamma;
        in.x = &xr, in.z = &xi, in.gamma = &g, in.n = 1, in.n_moving = 1;
        in.use_reference_kernel = true;
        ev.evaluate(flow, kin, in);
        cplx u = ev.velocity(0);
        if (!routh) { // remove the correction again: conj(u) += G/(4 pi i) x''/x'^2
            const ConformalMap m = kin.map(flow);
            const cplx z = ev.zeta(0);
            u += std::conj(gamma / (cplx(0, 4.0 * k_pi)) * ConformalMap::d2x_over_dx(z, flow.R) /
                           m.dx_dzeta(z));
        }
        return u;
    }
    double kirchhoff_routh(cplx x) const {
        const ConformalMap m = kin.map(flow);
        const cplx z = m.to_circle(x);
        return (std::norm(z) - flow.R * flow.R) * std::abs(m.dx_dzeta(z));
    }
    cplx integrate(cplx x, double T, int steps) const {
        const double h = T / steps;
        for (int i = 0; i < steps; ++i) {
            const cplx k1 = velocity(x), k2 = velocity(x + 0.5 * h * k1);
            const cplx k3 = velocity(x + 0.5 * h * k2), k4 = velocity(x + h * k3);
            x += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        }
        return x;
    }
};

VortexPath still_plate() {
    VortexPath p;
    p.flow.chord = 1.0, p.flow.R = 0.25, p.flow.u_inf = 0.0, p.flow.Gamma_b0 = 0.0;
    p.kin.alpha = 0.3; // an inclined plate: nothing is symmetric
    return p;
}

} // namespace

TEST_CASE("a vortex near a still plate keeps its Kirchhoff-Routh function", "[validation][routh]") {
    VortexPath p = still_plate();
    const cplx x0(0.2, 0.35);
    const double W0 = p.kirchhoff_routh(x0);
    // one revolution-scale run: the vortex passes round the trailing edge region
    const double T = 1.0;
    cplx x = x0;
    double worst = 0.0;
    for (int k = 0; k < 20; ++k) {
        x = p.integrate(x, T / 20, 100);
        worst = std::max(worst, std::abs(p.kirchhoff_routh(x) / W0 - 1.0));
    }
    INFO("moved " << std::abs(x - x0) << " m; KR drift " << worst);
    CHECK(std::abs(x - x0) > 0.1); // it really moved
    CHECK(worst < 1e-8);           // tolerance: RK4 at 2000 steps, measured ~3e-15

    // Without the Routh correction the same run leaves the level curve.
    p.routh = false;
    cplx y = x0;
    double drift = 0.0;
    for (int k = 0; k < 20; ++k) {
        y = p.integrate(y, T / 20, 100);
        drift = std::max(drift, std::abs(p.kirchhoff_routh(y) / W0 - 1.0));
    }
    INFO("drift without Routh " << drift);
    CHECK(drift > 1e-3);
}

TEST_CASE("the time integration is fourth order", "[validation][convergence]") {
    // Observed order p = log2(|x_h - x_h/2| / |x_h/2 - x_h/4|) of the RK4 stepper on the
    // single-vortex problem; expected 4, accepted 3.7 to 4.3.
    const VortexPath p = still_plate();
    const cplx x0(0.2, 0.35);
    const double T = 0.5;
    const cplx a = p.integrate(x0, T, 25), b = p.integrate(x0, T, 50), c = p.integrate(x0, T, 100);
    const double order = std::log2(std::abs(a - b) / std::abs(b - c));
    INFO("observed order " << order);
    CHECK(order > 3.7);
    CHECK(order < 4.3);
}
