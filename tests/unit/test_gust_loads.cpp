// Gust loads (docs/model.md, "Gusts"): the closed form plus the gust's increments
// (gust_load_increments) against an independent pressure integration over the plate,
//   Fn / rho = int [d(Delta phi)/dt + X gamma] ds,  M / rho = int s [...] ds,
// with the potential jump Delta phi of the whole flow integrated from dw/dzeta along the circle,
// its rate by fourth-order differences along the state's own rates (plate, vortices, gust),
// and X the mean tangential velocity relative to the plate plus the gust's; on random states
// with the gust front or the whole gust partly over the chord. Also: the Kutta term G makes
// the whole flow's dw/dzeta vanish at the trailing edge.
#include "wakesweep/model/aerodynamics.hpp"
#include "wakesweep/model/gust.hpp"

#include "support/random_plate.hpp"

#include <catch2/catch.hpp>

#include <functional>
#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {

struct State {
    FlowParams flow;
    PlateKinematics kin;
    std::vector<double> x, z, g, xd, zd; // vortices and the velocities they move with
    GustField gust;
    double t = 0;
};

State random_state(unsigned seed, GustType type) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    State s;
    wakesweep::test::random_plate(rng, 0.25, s.flow, s.kin);
    const ConformalMap map = s.kin.map(s.flow);
    for (int j = 0; j < 12; ++j) {
        const cplx zeta = std::polar(s.flow.R * (1.3 + 2.0 * std::abs(u(rng))), 3.1 * u(rng));
        const cplx p = map.to_physical(zeta);
        s.x.push_back(p.real()), s.z.push_back(p.imag()), s.g.push_back(u(rng));
        s.xd.push_back(s.flow.u_inf + 3.0 * u(rng)), s.zd.push_back(3.0 * u(rng));
    }
    GustSpec gs;
    gs.type = type;
    gs.amplitude = 0.1 * s.flow.u_inf * (1.0 + 0.5 * u(rng));
    gs.length = (type == GustType::one_minus_cosine ? 0.6 : 1.7) * s.flow.chord;
    gs.front = 0.0;
    s.gust = GustField(gs, s.flow.u_inf, s.flow.beta, cplx(0.0, 0.0));
    // Put the front (sharp, harmonic) or the gust's middle (1-cos) over the chord: xi at the
    // midchord within +-0.3 l of that place.
    const double xi_target =
        (type == GustType::one_minus_cosine ? 0.5 * gs.length : 0.0) + 0.3 * s.flow.chord * u(rng);
    s.t = (xi_target + std::real(s.kin.H * std::polar(1.0, -s.flow.beta))) / s.flow.u_inf;
    return s;
}

// The state advanced by tau along its own rates.
State advanced(const State& s, double tau) {
    State o = s;
    o.kin.H = s.kin.H + tau * s.kin.H_dot + 0.5 * tau * tau * s.kin.H_ddot;
    o.kin.H_dot = s.kin.H_dot + tau * s.kin.H_ddot;
    o.kin.alpha = s.kin.alpha + tau * s.kin.alpha_dot + 0.5 * tau * tau * s.kin.alpha_ddot;
    o.kin.alpha_dot = s.kin.alpha_dot + tau * s.kin.alpha_ddot;
    for (std::size_t j = 0; j < s.x.size(); ++j) o.x[j] += tau * s.xd[j], o.z[j] += tau * s.zd[j];
    o.t = s.t + tau;
    return o;
}

// Plain composite Gauss-Legendre on [a, b] (10 points per panel).
double integrate(const std::function<double(double)>& f, double a, double b, int panels) {
    static const double x[5] = {0.1488743389816312, 0.4333953941292472, 0.6794095682990244,
                                0.8650633666889845, 0.9739065285171717};
    static const double w[5] = {0.2955242247147529, 0.2692667193099963, 0.2190863625159820,
                                0.1494513491505806, 0.0666713443086881};
    double sum = 0, h = (b - a) / panels;
    for (int p = 0; p < panels; ++p) {
        const double c = a + h * (p + 0.5);
        for (int i = 0; i < 5; ++i)
            sum += 0.5 * h * w[i] * (f(c + 0.5 * h * x[i]) + f(c - 0.5 * h * x[i]));
    }
    return sum;
}

// The flow of a state: the wake evaluated with prescribed vortex velocities replaced by the
// test's, and the gust's Fourier coefficients.
struct Flow {
    WakeEvaluator ev;
    GustPlateTerms terms;
    State s;
    explicit Flow(const State& st) : s(st) {
        WakeEvaluator::Input in{};
        in.x = s.x.data(), in.z = s.z.data(), in.gamma = s.g.data();
        in.n = s.x.size(), in.n_moving = s.x.size();
        in.use_reference_kernel = true;
        ev.evaluate(s.flow, s.kin, in);
        terms = gust_plate_terms(s.gust, s.flow, s.kin, s.t);
    }
    // d phi / d theta on the circle, whole flow: -Im(zeta w'(zeta)).
    double phi_theta(double th) const {
        const cplx z = std::polar(s.flow.R, th);
        double g = -std::imag(z * ev.conj_velocity_circle(s.flow, s.kin, z));
        for (int k = 1; k <= k_gust_terms; ++k) g += terms.kp[k] * std::cos(k * th);
        return g;
    }
    double jump(double th) const { // Delta phi(theta), through the trailing edge
        return integrate([this](double a) { return phi_theta(a); }, -th, th, 64);
    }
};

// Breakpoints of the gust on the plate in theta (found here from xi directly).
std::vector<double> breaks(const State& s) {
    std::vector<double> out{0.0};
    const double ca = std::cos(s.kin.alpha + s.flow.beta);
    const double xi_mid = s.gust.xi(s.kin.H, s.t);
    std::vector<double> xb{0.0};
    if (s.gust.spec().type == GustType::one_minus_cosine) xb.push_back(s.gust.spec().length);
    for (double b : xb) {
        const double c = 2.0 * (xi_mid - b) / (ca * s.flow.chord);
        if (std::abs(c) < 1.0) out.push_back(std::acos(c));
    }
    out.push_back(k_pi);
    std::sort(out.begin(), out.end());
    return out;
}

} // namespace

TEST_CASE("gust loads: closed form and increments equal a pressure integration", "[loads][gust]") {
    // Tolerance 1e-8 relative to rho u l (u + w0) (issue 13); measured <= 1e-9 N/m absolute,
    // ~3e-12 relative (the rate's differences, step 1e-5 s, vortices >= 0.3 R off the circle).
    for (GustType type : {GustType::sharp_edged, GustType::one_minus_cosine, GustType::harmonic})
        for (unsigned seed = 1; seed <= 3; ++seed) {
            const State s = random_state(seed + 10 * static_cast<unsigned>(type), type);
            const Flow f0(s);
            // Primary: the model's route.
            WakeEvaluator ev;
            State sv = s;
            WakeEvaluator::Input in{};
            in.x = sv.x.data(), in.z = sv.z.data(), in.gamma = sv.g.data();
            in.n = sv.x.size(), in.n_moving = sv.x.size(), in.use_reference_kernel = true;
            ev.evaluate(s.flow, s.kin, in);
            // closed_form_loads takes the vortices' rates from the coefficients: use the test's
            // velocities (the same as in the finite differences).
            WakeCoefficients wc = ev.coefficients();
            const ConformalMap map = s.kin.map(s.flow);
            wc.a1_dot = wc.a2_dot = cplx(0, 0);
            for (std::size_t j = 0; j < s.x.size(); ++j) {
                const cplx zeta = ev.zeta(j);
                const cplx zd =
                    map.zeta_rate(zeta, cplx(s.xd[j], s.zd[j]), s.kin.H_dot, s.kin.alpha_dot);
                wc.a1_dot -= s.flow.R * s.g[j] * zd / (zeta * zeta);
                wc.a2_dot -= 2.0 * s.flow.R * s.flow.R * s.g[j] * zd / (zeta * zeta * zeta);
            }
            const Loads c = closed_form_loads(s.flow, s.kin, wc);
            const GustPlateTerms terms = gust_plate_terms(s.gust, s.flow, s.kin, s.t);
            const GustLoads gl =
                gust_load_increments(s.gust, s.flow, s.kin, s.t, terms, [&](cplx z) {
                    return ev.conj_velocity_circle(s.flow, s.kin, z);
                });
            const double Fn = c.Fn + gl.Fn, M = c.M + gl.M;

            // Independent: pressure integration with the rate by finite differences.
            const double h = 1e-5;
            const Flow fp1(advanced(s, h)), fm1(advanced(s, -h)), fp2(advanced(s, 2 * h)),
                fm2(advanced(s, -2 * h));
            const double l = s.flow.chord, ca = std::cos(s.kin.alpha + s.flow.beta);
            const double sa = std::sin(s.kin.alpha + s.flow.beta);
            const double xi_mid = s.gust.xi(s.kin.H, s.t);
            auto integrand = [&](double th, double weight_pow) {
                const double dphi_dt =
                    (-fp2.jump(th) + 8.0 * fp1.jump(th) - 8.0 * fm1.jump(th) + fm2.jump(th)) /
                    (12.0 * h);
                const double a = f0.phi_theta(th), b = f0.phi_theta(-th);
                const double mean = -(a - b) / (l * std::sin(th)); // (upper + lower)/2 along s
                const double dJ = a + b;                           // d(Delta phi)/d theta
                const double ugs = -s.gust.profile(xi_mid - 0.5 * l * std::cos(th) * ca) * sa;
                const double X = mean + s.kin.V_tau() + ugs;
                const double sw = weight_pow > 0 ? 0.5 * l * std::cos(th) : 1.0;
                return sw * (dphi_dt * 0.5 * l * std::sin(th) - X * dJ);
            };
            const std::vector<double> br = breaks(s);
            double Fn_p = 0, M_p = 0;
            for (std::size_t i = 0; i + 1 < br.size(); ++i) {
                Fn_p +=
                    integrate([&](double th) { return integrand(th, 0); }, br[i], br[i + 1], 32);
                M_p += integrate([&](double th) { return integrand(th, 1); }, br[i], br[i + 1], 32);
            }
            Fn_p *= s.flow.rho, M_p *= s.flow.rho;
            const double scale =
                s.flow.rho * s.flow.u_inf * l * (s.flow.u_inf + s.gust.spec().amplitude);
            INFO("type " << static_cast<int>(type) << " seed " << seed << ": dFn " << Fn - Fn_p
                         << " dM " << M - M_p << " Fn " << Fn << " vs " << Fn_p << ", M " << M
                         << " vs " << M_p << ", gust part " << gl.Fn << ", " << gl.M);
            CHECK(std::abs(Fn - Fn_p) < 1e-8 * scale);
            CHECK(std::abs(M - M_p) < 1e-8 * scale * l);
            CHECK(std::max(std::abs(gl.Fn), std::abs(gl.M) / l) > 1e-3 * scale); // the gust matters
        }
}

TEST_CASE("gust Kutta term: the whole flow's dw/dzeta vanishes at the trailing edge",
          "[loads][gust][kutta]") {
    // dw_g/dzeta(+R) = -i G / (2 pi R) with G = 2 pi sum k p_k = l int v_g (1 + cos theta):
    // the Kutta strength of the nascent vortex with G makes the series' velocity (truncated at
    // K terms, converging like the tail of sum k p_k) and the rest cancel. Checked on the
    // exact G against the series sum (1-cos gust of 0.6 chords over the plate, whose kinks make
    // the series converge like K^-2: measured 2.3e-4 and 3.4e-4 relative at K = 32; the model
    // uses the exact integrals for both edges). Tolerance 1e-3.
    const State s = random_state(5, GustType::one_minus_cosine);
    const GustPlateTerms t = gust_plate_terms(s.gust, s.flow, s.kin, s.t);
    double series = 0;
    for (int k = 1; k <= k_gust_terms; ++k) series += t.kp[k];
    CHECK(std::abs(2.0 * k_pi * series - t.kutta) < 1e-3 * std::abs(t.kutta));
    double series_le = 0;
    for (int k = 1; k <= k_gust_terms; ++k) series_le += (k % 2 != 0 ? 1.0 : -1.0) * t.kp[k];
    CHECK(std::abs(2.0 * k_pi * series_le - t.kutta_le) < 1e-3 * std::abs(t.kutta_le));
}
