#include "wakesweep/model/describing_function.hpp"

#include "wakesweep/model/flutter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wakesweep::model {

namespace {

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();
constexpr double k_deg = std::numbers::pi / 180.0;

double freeplay_part(const PitchNonlinearSpec& p, double da) {
    const double delta = p.freeplay_deg * k_deg;
    const double e = da - p.offset_deg * k_deg;
    if (e > delta) return e - delta;
    if (e < -delta) return e + delta;
    return 0.0;
}

// Bisection for h(x) = 0 on [a, b] with h(a) < 0 <= h(b) (or the reverse); robust at the
// freeplay corners where h has kinks.
template <class F>
double bisect(F&& h, double a, double b, double tol) {
    double ha = h(a);
    for (int it = 0; it < 200 && std::abs(b - a) > tol; ++it) {
        const double m = 0.5 * (a + b);
        const double hm = h(m);
        if ((hm < 0.0) == (ha < 0.0)) {
            a = m;
            ha = hm;
        } else {
            b = m;
        }
    }
    return 0.5 * (a + b);
}

// The section's (u / U_D)^2 per (m/s)^2: the quasi-steady aerodynamic pitch stiffness over
// k_alpha is 32 mu u^2 / (l^2 omega_alpha^2) (docs/model.md, static equilibrium).
double aero_stiffness_ratio(const SectionSpec& s, double u) {
    const double w = 2.0 * std::numbers::pi * s.f_alpha_hz;
    return 32.0 * s.mu * u * u / (s.chord * s.chord * w * w);
}

} // namespace

bool is_linear(const PitchNonlinearSpec& p) {
    return p.cubic == 0.0 && p.quintic == 0.0 && p.freeplay_deg == 0.0 && p.offset_deg == 0.0;
}

bool is_linear(const PlungeNonlinearSpec& p) {
    return p.cubic == 0.0;
}

bool is_linear(const NonlinearSpec& n) {
    return is_linear(n.alpha) && is_linear(n.z);
}

double pitch_restoring(const PitchNonlinearSpec& p, double da) {
    const bool freeplay = p.freeplay_deg > 0.0 || p.offset_deg != 0.0;
    const double linear = freeplay ? freeplay_part(p, da) : da;
    const double da2 = da * da;
    return linear + da * da2 * (p.cubic + p.quintic * da2);
}

double pitch_tangent_stiffness(const PitchNonlinearSpec& p, double da) {
    double linear = 1.0;
    if (p.freeplay_deg > 0.0 || p.offset_deg != 0.0) {
        const double e = da - p.offset_deg * k_deg;
        linear = std::abs(e) < p.freeplay_deg * k_deg ? 0.0 : 1.0;
    }
    const double da2 = da * da;
    return linear + da2 * (3.0 * p.cubic + 5.0 * p.quintic * da2);
}

double plunge_restoring(const PlungeNonlinearSpec& p, double dz, double chord) {
    return dz + p.cubic * dz * dz * dz / (chord * chord);
}

double plunge_tangent_stiffness(const PlungeNonlinearSpec& p, double dz, double chord) {
    return 1.0 + 3.0 * p.cubic * dz * dz / (chord * chord);
}

double freeplay_describing_function(double delta, double amplitude) {
    if (!(delta > 0.0)) return 1.0;
    if (amplitude <= delta) return 0.0;
    const double r = delta / amplitude;
    return 1.0 - (2.0 / std::numbers::pi) * (std::asin(r) + r * std::sqrt(1.0 - r * r));
}

double pitch_describing_function(const PitchNonlinearSpec& p, double amplitude) {
    if (p.offset_deg != 0.0) return k_nan; // a biased cycle: not modelled
    const double a2 = amplitude * amplitude;
    return freeplay_describing_function(p.freeplay_deg * k_deg, amplitude) +
           a2 * (0.75 * p.cubic + 0.625 * p.quintic * a2);
}

StaticEquilibrium static_equilibrium(const CaseSpec& spec, double u_inf) {
    const SectionSpec& sec = spec.section;
    const PitchNonlinearSpec& p = sec.nonlinear.alpha;
    StaticEquilibrium eq;
    const double theta = aero_stiffness_ratio(sec, u_inf);
    const bool pitch_free = spec.motion.free.alpha;
    double da = 0.0;
    if (pitch_free) {
        // Stable roots of h = f - theta da (h rising through zero), scanned on a grid over the
        // guard and refined by bisection; the one nearest zero (positive on a tie).
        const double guard = spec.solver.divergence.max_alpha_deg * k_deg;
        const auto h = [&](double x) { return pitch_restoring(p, x) - theta * x; };
        constexpr int n = 4000; // even: 0 is a grid point
        double best = k_nan;
        double prev_x = -guard, prev_h = h(prev_x);
        for (int i = 1; i <= n; ++i) {
            const double x = i == n / 2 ? 0.0 : guard * (2.0 * i / n - 1.0);
            const double hx = h(x);
            if (prev_h < 0.0 && hx >= 0.0) {
                const double root = hx == 0.0 ? x : bisect(h, prev_x, x, 1e-15 * guard);
                // a symmetric pair's roots differ by round-off: a tie within 1e-9 goes to +
                const double tie = 1e-9 * guard;
                if (!std::isfinite(best) || std::abs(root) < std::abs(best) - tie ||
                    (std::abs(std::abs(root) - std::abs(best)) <= tie && root > best))
                    best = root;
            }
            prev_x = x, prev_h = hx;
        }
        if (!std::isfinite(best)) {
            eq.exists = false;
            eq.alpha = eq.Hz = k_nan;
            eq.pitch_stiffness = eq.plunge_stiffness = k_nan;
            return eq;
        }
        da = best;
    }
    eq.exists = true;
    eq.alpha = da;
    eq.pitch_stiffness = pitch_tangent_stiffness(p, da);
    // Plunge: k_z g(dz) = rho u^2 pi l da (lift up for nose up, Hz up).
    const double l = sec.chord;
    const double mass = (std::numbers::pi / 4.0) * l * l * spec.flow.rho / sec.sigma;
    const double wz = 2.0 * std::numbers::pi * sec.f_z_hz;
    const double target =
        spec.motion.free.z && wz > 0.0
            ? spec.flow.rho * u_inf * u_inf * std::numbers::pi * l * da / (mass * wz * wz)
            : 0.0;
    const PlungeNonlinearSpec& pz = sec.nonlinear.z;
    double dz = target;
    if (!is_linear(pz) && target != 0.0) {
        // g rises from 0 to its turning point (softening) or for ever (hardening).
        const double limit =
            pz.cubic < 0.0 ? l / std::sqrt(-3.0 * pz.cubic) : std::abs(target) + 1.0;
        const double sgn = target > 0.0 ? 1.0 : -1.0;
        const auto h = [&](double x) {
            return plunge_restoring(pz, sgn * x, l) - std::abs(target);
        };
        if (h(limit) < 0.0) {
            dz = k_nan;
        } else {
            dz = sgn * bisect(h, 0.0, limit, 1e-15 * limit);
        }
    }
    if (!std::isfinite(dz)) {
        eq.exists = false;
        eq.Hz = k_nan;
        eq.plunge_stiffness = k_nan;
        return eq;
    }
    eq.Hz = dz;
    eq.plunge_stiffness = plunge_tangent_stiffness(pz, dz, l);
    return eq;
}

EquivalentFlutter equivalent_flutter(const CaseSpec& spec, double pitch_stiffness,
                                     double plunge_stiffness) {
    CaseSpec c = spec;
    c.motion.type = MotionType::aeroelastic;
    TypicalSection ts = typical_section(c);
    ts.pitch_stiffness = pitch_stiffness;
    ts.plunge_stiffness = plunge_stiffness;
    const FlutterPoint f = flutter_p(ts);
    return {f.speed * ts.b * ts.omega_alpha,
            f.frequency * ts.omega_alpha / (2.0 * std::numbers::pi), f.plunge_ratio};
}

std::vector<LimitCycle> describing_function_lcos(const CaseSpec& spec, double u_inf,
                                                 const LimitCycleOptions& options) {
    std::vector<LimitCycle> out;
    const PitchNonlinearSpec& p = spec.section.nonlinear.alpha;
    const PlungeNonlinearSpec& pz = spec.section.nonlinear.z;
    if (is_linear(spec.section.nonlinear) || p.offset_deg != 0.0) return out;
    const bool aeroelastic = spec.motion.type == MotionType::aeroelastic;
    if (aeroelastic && !spec.motion.free.alpha) return out;
    if (aeroelastic && !is_linear(pz) && !spec.motion.free.z) return out;
    if (!(u_inf > 0.0)) return out;
    const double delta = p.freeplay_deg * k_deg;
    const double a_hi = spec.solver.divergence.max_alpha_deg * k_deg;
    const double a_lo = delta > 0.0 ? delta * (1.0 + 1e-6) : options.min_amplitude;
    if (!(a_hi > a_lo)) return out;
    // The equivalent section at pitch amplitude a: N(a), and N_z at the plunge amplitude of its
    // own flutter mode (fixed point; a linear plunge spring needs one pass).
    const double b = 0.5 * spec.section.chord;
    const auto equivalent = [&](double a, LimitCycle& lc) {
        lc.amplitude = a;
        lc.stiffness = pitch_describing_function(p, a);
        lc.plunge_stiffness = 1.0;
        if (!(lc.stiffness > 0.0)) return EquivalentFlutter{k_nan, k_nan, k_nan};
        EquivalentFlutter ef = equivalent_flutter(spec, lc.stiffness, 1.0);
        if (!is_linear(pz)) {
            // h(nz) = N_z(A_z(nz)) - nz = 0 by the secant method from nz = 1 and its image.
            const double l2 = spec.section.chord * spec.section.chord;
            const auto image = [&](const EquivalentFlutter& e) {
                const double az = e.plunge_ratio * b * a;
                return 1.0 + 0.75 * pz.cubic * az * az / l2;
            };
            double x0 = 1.0, h0 = image(ef) - x0;
            double x1 = x0 + h0;
            bool converged = h0 == 0.0;
            for (int it = 0; it < 40 && !converged; ++it) {
                if (!(x1 > 0.0) || !std::isfinite(x1))
                    return EquivalentFlutter{k_nan, k_nan, k_nan};
                ef = equivalent_flutter(spec, lc.stiffness, x1);
                if (!std::isfinite(ef.plunge_ratio)) return EquivalentFlutter{k_nan, k_nan, k_nan};
                const double h1 = image(ef) - x1;
                if (std::abs(h1) <= 1e-12 * x1) {
                    converged = true;
                    break;
                }
                const double x2 = h1 == h0 ? x1 + h1 : x1 - h1 * (x1 - x0) / (h1 - h0);
                x0 = x1, h0 = h1, x1 = x2;
            }
            if (!converged) return EquivalentFlutter{k_nan, k_nan, k_nan};
            lc.plunge_stiffness = x1;
        }
        lc.plunge_amplitude = ef.plunge_ratio * b * a;
        return ef;
    };
    const auto g = [&](double a) {
        LimitCycle lc;
        return equivalent(a, lc).speed - u_inf;
    };
    const int n = std::max(options.scan_points, 4);
    const double ratio = std::pow(a_hi / a_lo, 1.0 / (n - 1));
    double prev_a = a_lo, prev_g = g(a_lo);
    for (int i = 1; i < n; ++i) {
        const double a = i == n - 1 ? a_hi : a_lo * std::pow(ratio, i);
        const double ga = g(a);
        if (std::isfinite(prev_g) && std::isfinite(ga) && ((prev_g < 0.0) != (ga < 0.0))) {
            const double root = bisect(g, prev_a, a, options.tolerance * a);
            LimitCycle lc;
            lc.frequency_hz = equivalent(root, lc).frequency_hz;
            lc.stable = ga > prev_g; // U_F(N(A)) - U rises through zero
            if (std::isfinite(lc.frequency_hz)) out.push_back(lc);
        }
        prev_a = a, prev_g = ga;
    }
    return out;
}

PredictedLco predicted_lco(const CaseSpec& spec) {
    PredictedLco out{k_nan, k_nan};
    if (spec.motion.type != MotionType::aeroelastic) return out;
    for (const LimitCycle& lc : describing_function_lcos(spec, spec.flow.u_inf))
        if (lc.stable) out = {lc.amplitude / k_deg, lc.frequency_hz};
    return out;
}

} // namespace wakesweep::model
