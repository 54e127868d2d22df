// Loads of the plate with a point-vortex wake: the paper's closed form (Eqs. 24-27, symbols
// restored in docs/model.md) against the independent vorticity-impulse route, the trailing-
// edge suction identity, independence of the map radius R, Kelvin's theorem by a contour
// integral, the Kutta condition, and the nascent vortex's increments against a finite
// difference of the impulse.
#include "wakesweep/model/aerodynamics.hpp"

#include "support/random_plate.hpp"

#include <catch2/catch.hpp>

#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {

struct RandomState {
    FlowParams flow;
    PlateKinematics kin;
    std::vector<double> x, z, g;
    cplx zeta_star;
};

RandomState random_state(unsigned seed, double R_over_l = 0.25) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    RandomState s;
    wakesweep::test::random_plate(rng, R_over_l, s.flow, s.kin);
    const ConformalMap map = s.kin.map(s.flow);
    const int n = 12;
    for (int j = 0; j < n; ++j) {
        const cplx zeta = std::polar(s.flow.R * (1.1 + 2.0 * std::abs(u(rng))), 3.1 * u(rng));
        const cplx p = map.to_physical(zeta);
        s.x.push_back(p.real()), s.z.push_back(p.imag()), s.g.push_back(u(rng));
    }
    s.zeta_star = cplx(s.flow.R * 1.15, 0.0);
    const cplx ps = map.to_physical(s.zeta_star); // a held (nascent) vortex in the last slot
    s.x.push_back(ps.real()), s.z.push_back(ps.imag()), s.g.push_back(0.3 * u(rng));
    return s;
}

WakeEvaluator::Input input_of(RandomState& s, bool flat) {
    WakeEvaluator::Input in{};
    in.x = s.x.data(), in.z = s.z.data(), in.gamma = s.g.data();
    in.n = s.x.size(), in.n_moving = s.x.size() - 1, in.fixed_zeta = &s.zeta_star;
    in.flat_wake = flat;
    in.use_reference_kernel = true;
    return in;
}

double rel(double a, double b, double scale) {
    return std::abs(a - b) / scale;
}

} // namespace

TEST_CASE("closed-form loads equal the impulse route on random states", "[loads]") {
    // Tolerance 1e-8 relative (issue 2); in practice they agree to ~1e-13. Free wake (vortices
    // force free), flat wake (vortices not force free) and one held vortex all occur.
    for (unsigned seed = 1; seed <= 20; ++seed) {
        for (bool flat : {false, true}) {
            RandomState s = random_state(seed);
            WakeEvaluator ev;
            ev.evaluate(s.flow, s.kin, input_of(s, flat));
            const Loads c = closed_form_loads(s.flow, s.kin, ev.coefficients());
            const Loads i = impulse_loads(s.flow, s.kin, ev.arrays(s.g.data(), true));
            const double scale = std::abs(c.Fn) + std::abs(c.M) + std::abs(c.Ft) + 1.0;
            INFO("seed " << seed << (flat ? " flat" : " free"));
            CHECK(rel(c.Fn, i.Fn, scale) < 1e-8);
            CHECK(rel(c.M, i.M, scale) < 1e-8);
            // impulse gives the total tangential force: leading-edge suction plus pressure part
            CHECK(rel(c.leading_edge_suction + c.Ft, i.tangential_total, scale) < 1e-8);
            // Eq. 25's F_tau is the trailing-edge suction pi rho R^2 |w'(R)|^2 / l
            const double te = s.flow.rho * k_pi * s.flow.R * s.flow.R *
                              std::norm(ev.coefficients().dw_te) / s.flow.chord;
            CHECK(rel(c.trailing_edge_suction, te, scale) < 1e-10);
        }
    }
}

TEST_CASE("loads do not depend on the radius of the circle plane", "[loads]") {
    // The map radius R is arbitrary (paper Eq. 11); same physical state, R = l/4 and R = 0.8 l.
    RandomState a = random_state(42, 0.25), b = random_state(42, 0.8);
    const ConformalMap ma = a.kin.map(a.flow), mb = b.kin.map(b.flow);
    // put b's vortices at a's physical positions, the held one at the same physical point
    b.x = a.x, b.z = a.z, b.g = a.g;
    b.zeta_star = mb.to_circle(ma.to_physical(a.zeta_star));
    WakeEvaluator ea, eb;
    ea.evaluate(a.flow, a.kin, input_of(a, false));
    eb.evaluate(b.flow, b.kin, input_of(b, false));
    const Loads la = closed_form_loads(a.flow, a.kin, ea.coefficients());
    const Loads lb = closed_form_loads(b.flow, b.kin, eb.coefficients());
    const double scale = std::abs(la.Fn) + std::abs(la.M) + 1.0;
    CHECK(rel(la.Fn, lb.Fn, scale) < 1e-10);
    CHECK(rel(la.M, lb.M, scale) < 1e-10);
    CHECK(rel(la.Ft, lb.Ft, scale) < 1e-10);
    CHECK(std::abs(ea.coefficients().Gamma_b - eb.coefficients().Gamma_b) < 1e-14);
    for (std::size_t j = 0; j + 1 < a.x.size(); ++j)
        CHECK(std::abs(ea.velocity(j) - eb.velocity(j)) < 1e-10 * (1.0 + std::abs(ea.velocity(j))));
}

TEST_CASE("Kelvin: the circulation around the plate is Gamma_b0 minus the wake's",
          "[loads][kelvin]") {
    // Contour integral of dw/dzeta on |zeta| = 1.05 R (encloses the images and the centre, no
    // wake vortex): Re of the integral is the circulation. Trapezoid rule, spectrally accurate.
    RandomState s = random_state(9);
    WakeEvaluator ev;
    ev.evaluate(s.flow, s.kin, input_of(s, false));
    const int m = 4096;
    cplx integral(0, 0);
    for (int k = 0; k < m; ++k) {
        const double th = 2.0 * k_pi * k / m;
        const cplx zeta = std::polar(1.05 * s.flow.R, th);
        const cplx dz = cplx(0, 1) * zeta * (2.0 * k_pi / m);
        integral += ev.conj_velocity_circle(s.flow, s.kin, zeta) * dz;
    }
    double wake = 0;
    for (double g : s.g) wake += g;
    CHECK(integral.real() == Approx(s.flow.Gamma_b0 - wake).margin(1e-11));
    CHECK(ev.coefficients().Gamma_b == Approx(s.flow.Gamma_b0 - wake).margin(1e-14));
    CHECK(std::abs(integral.imag()) < 1e-11); // no source: the plate is impermeable
}

TEST_CASE("the Kutta strength makes dw/dzeta vanish at the trailing edge", "[loads][kutta]") {
    // Eq. 20 in Kelvin-consistent form: pi l U_e + Gamma_b0 + sum Gamma kappa = 0.
    RandomState s = random_state(3);
    WakeEvaluator ev;
    WakeEvaluator::Input in = input_of(s, false);
    const std::size_t nf = s.x.size() - 1;
    const double W = ev.locate(s.flow, s.kin, in, nf);
    s.g[nf] = -(k_pi * s.flow.chord * kutta_Ue(s.flow, s.kin) + s.flow.Gamma_b0 + W) /
              kutta_kappa(s.zeta_star, s.flow.R);
    ev.finish(s.flow, s.kin, in);
    const double scale = s.flow.u_inf * s.flow.chord / s.flow.R;
    CHECK(std::abs(ev.coefficients().dw_te) < 1e-12 * scale);
    const Loads c = closed_form_loads(s.flow, s.kin, ev.coefficients());
    CHECK(std::abs(c.Ft) < 1e-10 * (std::abs(c.Fn) + 1.0)); // no trailing-edge suction
    // the rate of kappa along a path, by finite differences
    const cplx z(0.4, 0.2), zd(3.0, -1.0);
    const double h = 1e-7;
    const double fd = (kutta_kappa(z + h * zd, 0.25) - kutta_kappa(z - h * zd, 0.25)) / (2 * h);
    CHECK(kutta_kappa_rate(z, zd, 0.25) == Approx(fd).epsilon(1e-6));
}

TEST_CASE("nascent-vortex increments are the rate of the impulse", "[loads][nascent]") {
    // F/rho = d(n Q)/dt + i Gamma_b0 (H_dot - u_inf) and M/rho = dA/dt - Im(conj(H_dot - u) P)
    // with A = pi l^4 alpha_dot / 128 + sum Gamma g + Gamma_b l^2/16 (docs/model.md); the state
    // is advanced along its own rates, the held vortex grows at Gamma_dot. Fourth-order central
    // differences (step 2e-5 s, small enough that no vortex path nears the plate; round-off ~1e-7),
    // tolerance 1e-6 relative.
    RandomState s = random_state(17);
    const std::size_t nf = s.x.size() - 1;
    const double gdot = 7.0, h = 2e-5;
    WakeEvaluator ev;
    ev.evaluate(s.flow, s.kin, input_of(s, false));
    const Loads base = impulse_loads(s.flow, s.kin, ev.arrays(s.g.data(), false));
    const Loads inc = nascent_vortex_loads(s.flow, s.kin, s.zeta_star, 0.0, gdot,
                                           ev.local_velocity(nf), ev.velocity(nf));
    const double l = s.flow.chord, R = s.flow.R;
    auto impulse_at = [&](double dt, cplx& nQ, double& A) {
        PlateKinematics k = s.kin;
        k.H += s.kin.H_dot * dt + 0.5 * s.kin.H_ddot * dt * dt;
        k.H_dot += s.kin.H_ddot * dt;
        k.alpha += s.kin.alpha_dot * dt + 0.5 * s.kin.alpha_ddot * dt * dt;
        k.alpha_dot += s.kin.alpha_ddot * dt;
        const ConformalMap m = k.map(s.flow);
        cplx S(0, 0);
        double ang = 0, gsum = 0;
        for (std::size_t j = 0; j <= nf; ++j) {
            cplx zeta;
            double g = s.g[j];
            if (j < nf) {
                zeta = m.to_circle(cplx(s.x[j], s.z[j]) + ev.velocity(j) * dt);
            } else {
                zeta = s.zeta_star;
                g += gdot * dt;
            }
            S += g * (zeta - R * R / std::conj(zeta));
            const cplx r = m.to_physical(zeta) - k.H;
            ang +=
                g * (0.5 * std::norm(r) - (l * l * R * R / 16.0) * std::real(1.0 / (zeta * zeta)));
            gsum += g;
        }
        const double U = s.flow.u_inf * std::sin(k.alpha + s.flow.beta) - k.V_n();
        nQ = plate_normal(k.alpha) * ((k_pi / 4.0) * l * l * U + (l / (4.0 * R)) * S);
        A = (k_pi / 128.0) * l * l * l * l * k.alpha_dot + ang +
            (s.flow.Gamma_b0 - gsum) * l * l / 16.0;
    };
    cplx q[5];
    double a[5];
    for (int k = 0; k < 5; ++k) impulse_at((k - 2) * h, q[k], a[k]);
    const cplx dnQ = (q[0] - 8.0 * q[1] + 8.0 * q[3] - q[4]) / (12.0 * h);
    const double dA = (a[0] - 8.0 * a[1] + 8.0 * a[3] - a[4]) / (12.0 * h);
    const cplx u_inf = s.flow.u_inf * std::polar(1.0, s.flow.beta);
    const cplx F = s.flow.rho * (dnQ + cplx(0, 1) * s.flow.Gamma_b0 * (s.kin.H_dot - u_inf));
    const cplx P = -q[2];
    const double M = s.flow.rho * (dA - std::imag(std::conj(s.kin.H_dot - u_inf) * P));
    const cplx n = plate_normal(s.kin.alpha);
    const double Fn = std::real(F * std::conj(n));
    const double scale = std::abs(Fn) + std::abs(M) + 1.0;
    CHECK(rel(base.Fn + inc.Fn, Fn, scale) < 1e-6);
    CHECK(rel(base.M + inc.M, M, scale) < 1e-6);
    // and the increment is not negligible in this test
    CHECK(std::abs(inc.Fn) > 1e-3 * scale);
}
