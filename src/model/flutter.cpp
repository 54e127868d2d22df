#include "wakesweep/model/flutter.hpp"

#include "wakesweep/model/describing_function.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace wakesweep::model {

namespace {

using cd = std::complex<double>;

constexpr double k_nan = std::numeric_limits<double>::quiet_NaN();
constexpr double k_newton_tolerance = 1e-13; // relative step at which Newton has converged
constexpr int k_newton_iterations = 60;
constexpr int k_pk_iterations = 200;

enum class Method { p, pk };

bool section_is_valid(const TypicalSection& s) {
    const bool finite = std::isfinite(s.mu_c) && std::isfinite(s.r_alpha2) &&
                        std::isfinite(s.omega_ratio) && std::isfinite(s.a) &&
                        std::isfinite(s.x_alpha) && std::isfinite(s.zeta_h) &&
                        std::isfinite(s.zeta_alpha) && std::isfinite(s.pitch_stiffness) &&
                        std::isfinite(s.plunge_stiffness);
    return finite && s.mu_c > 0.0 && s.pitch_stiffness > 0.0 && s.plunge_stiffness > 0.0 &&
           s.r_alpha2 > 0.0 && s.omega_ratio > 0.0 && (s.plunge_free || s.pitch_free);
}

// The aeroelastic determinant of flutter.hpp and the root finders of the two methods.
struct System {
    TypicalSection s;
    LiftDeficiency lift;
    Method method;

    // det A(lambda; V) of the free block and its lambda-derivative, given C and dC/dlambda.
    void determinant(cd lam, double v, cd c, cd dc, cd& det, cd& ddet) const {
        const double mu = s.mu_c;
        const double a = s.a;
        const double w = s.omega_ratio;
        const double r2 = s.r_alpha2;
        const double m11 = 1.0 + 1.0 / mu;
        const double m12 = s.x_alpha - a / mu;
        const double m22 = r2 + (0.125 + a * a) / mu;
        const double lift_moment = (1.0 + 2.0 * a) / mu; // 2 (a + 1/2) / mu
        const cd q_xi = v * lam;
        const cd q_alpha = v * v + (0.5 - a) * v * lam;
        const double dq_xi = v;
        const double dq_alpha = (0.5 - a) * v;
        const cd cq_xi = c * q_xi;
        const cd cq_alpha = c * q_alpha;
        const cd dcq_xi = dc * q_xi + c * dq_xi;
        const cd dcq_alpha = dc * q_alpha + c * dq_alpha;

        const cd a11 = m11 * lam * lam + 2.0 * s.zeta_h * w * lam + w * w * s.plunge_stiffness +
                       (2.0 / mu) * cq_xi;
        const cd d11 = 2.0 * m11 * lam + 2.0 * s.zeta_h * w + (2.0 / mu) * dcq_xi;
        const cd a22 = m22 * lam * lam + (0.5 - a) * v * lam / mu + 2.0 * s.zeta_alpha * r2 * lam +
                       r2 * s.pitch_stiffness - lift_moment * cq_alpha;
        const cd d22 = 2.0 * m22 * lam + (0.5 - a) * v / mu + 2.0 * s.zeta_alpha * r2 -
                       lift_moment * dcq_alpha;
        if (!s.pitch_free) {
            det = a11;
            ddet = d11;
            return;
        }
        if (!s.plunge_free) {
            det = a22;
            ddet = d22;
            return;
        }
        const cd a12 = m12 * lam * lam + v * lam / mu + (2.0 / mu) * cq_alpha;
        const cd d12 = 2.0 * m12 * lam + v / mu + (2.0 / mu) * dcq_alpha;
        const cd a21 = m12 * lam * lam - lift_moment * cq_xi;
        const cd d21 = 2.0 * m12 * lam - lift_moment * dcq_xi;
        det = a11 * a22 - a12 * a21;
        ddet = d11 * a22 + a11 * d22 - d12 * a21 - a12 * d21;
    }

    // |xi / alpha| of the null vector of A at a root (first row: A11 xi + A12 alpha = 0).
    double plunge_ratio(cd lam, double v) const {
        if (!s.plunge_free || !s.pitch_free || !(v > 0.0)) return k_nan;
        const cd c = method == Method::p ? lift_deficiency(lift, lam / v).value : pk_c(lam, v);
        const double mu = s.mu_c;
        const double w = s.omega_ratio;
        const cd a11 = (1.0 + 1.0 / mu) * lam * lam + 2.0 * s.zeta_h * w * lam +
                       w * w * s.plunge_stiffness + (2.0 / mu) * c * (v * lam);
        const cd a12 = (s.x_alpha - s.a / mu) * lam * lam + v * lam / mu +
                       (2.0 / mu) * c * (v * v + (0.5 - s.a) * v * lam);
        return std::abs(a12 / a11);
    }

    // Newton's method on det, with C(p = lambda/V) and its derivative (exact p method) or with
    // a frozen value c (inner loop of p-k). Steps are limited so that it stays near its start.
    bool newton(cd& lam, double v, bool frozen, cd c_frozen) const {
        for (int it = 0; it < k_newton_iterations; ++it) {
            cd c = c_frozen;
            cd dc(0.0, 0.0);
            if (!frozen && v > 0.0) {
                const ValueAndDerivative vd = lift_deficiency(lift, lam / v);
                c = vd.value;
                dc = vd.derivative / v;
            }
            cd det, ddet;
            determinant(lam, v, c, dc, det, ddet);
            if (!(std::isfinite(std::abs(det)) && std::isfinite(std::abs(ddet))) ||
                ddet == cd(0.0, 0.0))
                return false;
            cd step = det / ddet;
            const double limit = 0.25 * std::max(std::abs(lam), 0.05);
            if (std::abs(step) > limit) step *= limit / std::abs(step);
            lam -= step;
            if (std::abs(step) <= k_newton_tolerance * std::max(1.0, std::abs(lam)))
                return std::isfinite(std::abs(lam));
        }
        return false;
    }

    cd pk_c(cd lam, double v) const {
        const double k = lam.imag() / v;
        return lift == LiftDeficiency::jones ? jones_c(k) : theodorsen_c(k);
    }

    // The method's root near `guess` at speed v.
    bool solve(cd guess, double v, cd& root) const {
        root = guess;
        if (v <= 0.0) return newton(root, 0.0, true, cd(0.0, 0.0));
        if (method == Method::p) return newton(root, v, false, cd(0.0, 0.0));
        // p-k: C at the real reduced frequency of the current root, iterated to consistency
        for (int it = 0; it < k_pk_iterations; ++it) {
            cd next = root;
            if (!newton(next, v, true, pk_c(root, v))) return false;
            const double change = std::abs(next - root);
            root = next;
            if (change <= k_newton_tolerance * std::max(1.0, std::abs(root))) return true;
        }
        return false;
    }
};

struct StructuralMode {
    cd lambda;
    ModeKind kind;
    bool valid;
};

// Roots of lambda^2 M + lambda D + E = 0 (the V = 0 limit of A: structure plus added mass),
// Im > 0, ordered by frequency, labelled by their kinetic-energy share.
std::vector<StructuralMode> structural_modes(const TypicalSection& s) {
    const double mu = s.mu_c;
    const double m11 = 1.0 + 1.0 / mu;
    const double m12 = s.x_alpha - s.a / mu;
    const double m22 = s.r_alpha2 + (0.125 + s.a * s.a) / mu;
    const double d11 = 2.0 * s.zeta_h * s.omega_ratio;
    const double d22 = 2.0 * s.zeta_alpha * s.r_alpha2;
    const double e11 = s.omega_ratio * s.omega_ratio * s.plunge_stiffness;
    const double e22 = s.r_alpha2 * s.pitch_stiffness;
    auto one_dof = [](double m, double d, double e, ModeKind kind) {
        const double disc = d * d - 4.0 * m * e;
        if (disc >= 0.0) return StructuralMode{cd(k_nan, k_nan), kind, false};
        return StructuralMode{cd(-d, std::sqrt(-disc)) / (2.0 * m), kind, true};
    };
    if (!s.pitch_free) return {one_dof(m11, d11, e11, ModeKind::plunge)};
    if (!s.plunge_free) return {one_dof(m22, d22, e22, ModeKind::pitch)};

    Eigen::Matrix2d m, d, e;
    m << m11, m12, m12, m22;
    d << d11, 0.0, 0.0, d22;
    e << e11, 0.0, 0.0, e22;
    const Eigen::Matrix2d m_inv = m.inverse();
    Eigen::Matrix4d companion = Eigen::Matrix4d::Zero();
    companion.block<2, 2>(0, 2) = Eigen::Matrix2d::Identity();
    companion.block<2, 2>(2, 0) = -m_inv * e;
    companion.block<2, 2>(2, 2) = -m_inv * d;
    const Eigen::EigenSolver<Eigen::Matrix4d> solver(companion);
    struct Found {
        cd lambda;
        double plunge_share;
    };
    std::vector<Found> found;
    for (int j = 0; j < 4; ++j) {
        const cd lam = solver.eigenvalues()(j);
        if (lam.imag() <= 1e-12 * std::abs(lam)) continue;
        const cd xi = solver.eigenvectors()(0, j);
        const cd alpha = solver.eigenvectors()(1, j);
        const double energy_xi = std::norm(xi);
        const double energy_alpha = s.r_alpha2 * std::norm(alpha);
        found.push_back({lam, energy_xi / (energy_xi + energy_alpha)});
    }
    std::sort(found.begin(), found.end(),
              [](const Found& x, const Found& y) { return x.lambda.imag() < y.lambda.imag(); });
    std::vector<StructuralMode> modes;
    if (found.size() == 2) {
        const bool first_is_plunge = found[0].plunge_share >= found[1].plunge_share;
        modes.push_back(
            {found[0].lambda, first_is_plunge ? ModeKind::plunge : ModeKind::pitch, true});
        modes.push_back(
            {found[1].lambda, first_is_plunge ? ModeKind::pitch : ModeKind::plunge, true});
    } else if (found.size() == 1) {
        const ModeKind kind = found[0].plunge_share >= 0.5 ? ModeKind::plunge : ModeKind::pitch;
        const ModeKind other = kind == ModeKind::plunge ? ModeKind::pitch : ModeKind::plunge;
        modes.push_back({found[0].lambda, kind, true});
        modes.push_back({cd(k_nan, k_nan), other, false});
    } else {
        modes.push_back({cd(k_nan, k_nan), ModeKind::plunge, false});
        modes.push_back({cd(k_nan, k_nan), ModeKind::pitch, false});
    }
    return modes;
}

// Follows all roots together in V with a secant predictor and Newton corrector; a step is
// accepted when every root converged close to its prediction and the roots stay apart,
// otherwise it is halved. A root that cannot be followed (or becomes real) is dropped.
class Tracker {
  public:
    explicit Tracker(const System& system) : m_system(&system) {
        for (const StructuralMode& mode : structural_modes(system.s)) {
            m_lambda.push_back(mode.lambda);
            m_kind.push_back(mode.kind);
            m_valid.push_back(mode.valid);
        }
        m_previous = m_lambda;
    }

    void advance(double v_target) {
        while (m_v < v_target) {
            const double remaining = v_target - m_v;
            const double cap = 0.02 + 0.05 * m_v;
            const double h = std::min({m_h, remaining, cap});
            const double v_new = h == remaining ? v_target : m_v + h; // land exactly on target
            if (try_step(v_new)) {
                m_h = std::min(1.5 * m_h, cap);
            } else {
                m_h = 0.5 * h;
                if (m_h < 1e-10 * (1.0 + m_v)) {
                    drop_failing(v_new);
                    m_h = 1e-3;
                }
            }
            if (!any_valid()) {
                m_v = v_target;
                return;
            }
        }
    }

    double speed() const { return m_v; }
    std::size_t size() const { return m_lambda.size(); }
    cd lambda(std::size_t i) const { return m_valid[i] ? m_lambda[i] : cd(k_nan, k_nan); }
    bool valid(std::size_t i) const { return m_valid[i]; }
    ModeKind kind(std::size_t i) const { return m_kind[i]; }
    bool any_valid() const {
        return std::any_of(m_valid.begin(), m_valid.end(), [](bool b) { return b; });
    }

  private:
    cd predict(std::size_t i, double v_new) const {
        if (!m_has_previous) return m_lambda[i];
        return m_lambda[i] + (m_lambda[i] - m_previous[i]) * ((v_new - m_v) / (m_v - m_v_previous));
    }

    // Solve every valid root at v_new; true (and state updated) if the step is acceptable.
    bool try_step(double v_new) {
        const std::size_t n = m_lambda.size();
        std::vector<cd> predicted(n), solved(n);
        for (std::size_t i = 0; i < n; ++i)
            if (m_valid[i]) predicted[i] = predict(i, v_new);
        for (std::size_t i = 0; i < n; ++i) {
            if (!m_valid[i]) continue;
            if (!step_ok(i, predicted, solved, v_new)) return false;
        }
        m_previous = m_lambda;
        m_v_previous = m_v;
        for (std::size_t i = 0; i < n; ++i)
            if (m_valid[i]) m_lambda[i] = solved[i];
        m_v = v_new;
        m_has_previous = true;
        return true;
    }

    bool step_ok(std::size_t i, const std::vector<cd>& predicted, std::vector<cd>& solved,
                 double v_new) const {
        if (!m_system->solve(predicted[i], v_new, solved[i])) return false;
        if (solved[i].imag() <= 1e-9) return false; // non-oscillatory: on the cut of C
        const double correction = std::abs(solved[i] - predicted[i]);
        if (correction > 0.1 * std::max(std::abs(predicted[i]), 0.05)) return false;
        for (std::size_t j = 0; j < predicted.size(); ++j) {
            if (j == i || !m_valid[j]) continue;
            if (correction > 0.3 * std::abs(predicted[i] - predicted[j])) return false;
        }
        return true;
    }

    void drop_failing(double v_new) {
        const std::size_t n = m_lambda.size();
        std::vector<cd> predicted(n), solved(n);
        for (std::size_t i = 0; i < n; ++i)
            if (m_valid[i]) predicted[i] = predict(i, v_new);
        std::vector<bool> failing(n, false);
        for (std::size_t i = 0; i < n; ++i)
            if (m_valid[i]) failing[i] = !step_ok(i, predicted, solved, v_new);
        bool dropped = false;
        for (std::size_t i = 0; i < n; ++i)
            if (failing[i]) {
                m_valid[i] = false;
                dropped = true;
            }
        if (!dropped) // every root passes alone; their mutual checks failed: drop all
            std::fill(m_valid.begin(), m_valid.end(), false);
        m_has_previous = false;
    }

    const System* m_system;
    std::vector<cd> m_lambda, m_previous;
    std::vector<ModeKind> m_kind;
    std::vector<bool> m_valid;
    double m_v = 0.0;
    double m_v_previous = 0.0;
    double m_h = 1e-3;
    bool m_has_previous = false;
};

// Brent's method (Brent 1973, ch. 4) for f(x) = 0 on [a, b] with f(a) f(b) <= 0.
template <class F>
double brent(F&& f, double a, double b, double fa, double fb, double xtol) {
    if (fa == 0.0) return a;
    if (fb == 0.0) return b;
    double c = a, fc = fa, d = b - a, e = d;
    for (int it = 0; it < 200; ++it) {
        if ((fb > 0.0) == (fc > 0.0)) {
            c = a;
            fc = fa;
            d = e = b - a;
        }
        if (std::abs(fc) < std::abs(fb)) {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        const double tol = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * xtol;
        const double m = 0.5 * (c - b);
        if (std::abs(m) <= tol || fb == 0.0) return b;
        if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
            const double s = fb / fa;
            double p, q;
            if (a == c) {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                const double qq = fa / fc;
                const double r = fb / fc;
                p = s * (2.0 * m * qq * (qq - r) - (b - a) * (r - 1.0));
                q = (qq - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if (p > 0.0)
                q = -q;
            else
                p = -p;
            if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
        fb = f(b);
        if (!std::isfinite(fb)) return k_nan;
    }
    return b;
}

double automatic_max_speed(const TypicalSection& s) {
    return 4.0 * std::sqrt(s.mu_c * std::max(s.r_alpha2 * s.pitch_stiffness,
                                             s.omega_ratio * s.omega_ratio * s.plunge_stiffness)) +
           2.0;
}

FlutterPoint find_flutter(const TypicalSection& section, const FlutterOptions& options,
                          Method method) {
    FlutterPoint none{k_nan, k_nan, k_nan, ModeKind::pitch};
    if (!section_is_valid(section)) return none;
    const System system{section, options.lift, method};
    const double v_max = options.max_speed > 0.0 ? options.max_speed : automatic_max_speed(section);
    if (!std::isfinite(v_max)) return none;
    const int n = std::max(options.scan_points, 2);
    Tracker tracker(system);
    for (int j = 1; j <= n && tracker.any_valid(); ++j) {
        const Tracker before = tracker;
        const double v_lo = before.speed();
        const double v_hi = v_max * j / n;
        tracker.advance(v_hi);
        FlutterPoint best = none;
        for (std::size_t i = 0; i < tracker.size(); ++i) {
            if (!before.valid(i) || !tracker.valid(i)) continue;
            const double g_lo = before.lambda(i).real();
            const double g_hi = tracker.lambda(i).real();
            if (!(g_lo < 0.0 && g_hi >= 0.0)) continue;
            auto growth = [&](double v) {
                Tracker t = before;
                t.advance(v);
                return t.valid(i) ? t.lambda(i).real() : k_nan;
            };
            const double v_f = brent(growth, v_lo, v_hi, g_lo, g_hi, options.tolerance * v_hi);
            if (!std::isfinite(v_f) || (std::isfinite(best.speed) && v_f >= best.speed)) continue;
            Tracker t = before;
            t.advance(v_f);
            const double omega = t.lambda(i).imag();
            best = {v_f, omega, omega / v_f, t.kind(i)};
            best.plunge_ratio = system.plunge_ratio(t.lambda(i), v_f);
        }
        if (std::isfinite(best.speed)) return best;
    }
    return none;
}

std::vector<ModeRoot> roots_at(const TypicalSection& section, double speed, LiftDeficiency lift,
                               Method method) {
    if (!section_is_valid(section) || !(speed >= 0.0) || !std::isfinite(speed)) return {};
    const System system{section, lift, method};
    Tracker tracker(system);
    tracker.advance(speed);
    std::vector<ModeRoot> roots;
    for (std::size_t i = 0; i < tracker.size(); ++i)
        roots.push_back({tracker.lambda(i), tracker.kind(i), tracker.valid(i)});
    return roots;
}

} // namespace

std::vector<ModeRoot> p_method_roots(const TypicalSection& section, double speed,
                                     LiftDeficiency lift) {
    return roots_at(section, speed, lift, Method::p);
}

std::vector<ModeRoot> pk_method_roots(const TypicalSection& section, double speed,
                                      LiftDeficiency lift) {
    return roots_at(section, speed, lift, Method::pk);
}

FlutterPoint flutter_p(const TypicalSection& section, const FlutterOptions& options) {
    return find_flutter(section, options, Method::p);
}

FlutterPoint flutter_pk(const TypicalSection& section, const FlutterOptions& options) {
    return find_flutter(section, options, Method::pk);
}

double divergence_speed(const TypicalSection& section) {
    if (!section_is_valid(section) || !section.pitch_free) return k_nan;
    const double lever = 1.0 + 2.0 * section.a;
    if (lever <= 0.0) return k_nan;
    return std::sqrt(section.mu_c * section.r_alpha2 * section.pitch_stiffness / lever);
}

TypicalSection typical_section(const CaseSpec& spec) {
    const SectionSpec& sec = spec.section;
    TypicalSection s;
    s.mu_c = 1.0 / sec.sigma;
    s.r_alpha2 = sec.sigma / (8.0 * sec.mu);
    s.x_alpha = 0.0;
    s.a = 0.0;
    s.omega_ratio = sec.f_z_hz / sec.f_alpha_hz;
    s.zeta_h = sec.damping.z;
    s.zeta_alpha = sec.damping.alpha;
    const bool aeroelastic = spec.motion.type == MotionType::aeroelastic;
    s.plunge_free = !aeroelastic || spec.motion.free.z;
    s.pitch_free = !aeroelastic || spec.motion.free.alpha;
    s.b = 0.5 * sec.chord;
    s.omega_alpha = 2.0 * std::numbers::pi * sec.f_alpha_hz;
    return s;
}

std::vector<ModeEigenvalue> p_method_eigenvalues(const CaseSpec& spec, double u_inf) {
    TypicalSection s = typical_section(spec);
    std::vector<ModeEigenvalue> out;
    if (!is_linear(spec.section.nonlinear)) {
        // Nonlinear springs: linearised about the static equilibrium at this speed (tangent
        // stiffnesses); none within the divergence guard: no eigenvalues.
        const StaticEquilibrium eq = static_equilibrium(spec, u_inf);
        if (!eq.exists) {
            for (const StructuralMode& m : structural_modes(s))
                out.push_back({k_nan, k_nan, m.kind});
            return out;
        }
        s.pitch_stiffness = eq.pitch_stiffness;
        s.plunge_stiffness = eq.plunge_stiffness;
    }
    for (const ModeRoot& root : p_method_roots(s, u_inf / (s.b * s.omega_alpha))) {
        const cd lambda = root.lambda * s.omega_alpha;
        out.push_back({-lambda.real(), lambda.imag() / (2.0 * std::numbers::pi), root.kind});
    }
    return out;
}

LinearResults linear_results(const CaseSpec& spec) {
    const TypicalSection s = typical_section(spec);
    const double speed_unit = s.b * s.omega_alpha; // U per unit V [m/s]
    const FlutterPoint flutter = flutter_p(s);
    LinearResults r{};
    r.flutter_speed = flutter.speed * speed_unit;
    r.flutter_frequency_hz = flutter.frequency * s.omega_alpha / (2.0 * std::numbers::pi);
    r.flutter_reduced_frequency = flutter.reduced_frequency;
    r.divergence_speed = divergence_speed(s) * speed_unit;
    r.plunge_decay_rate = r.plunge_frequency_hz = k_nan;
    r.pitch_decay_rate = r.pitch_frequency_hz = k_nan;
    for (const ModeEigenvalue& mode : p_method_eigenvalues(spec, spec.flow.u_inf)) {
        if (mode.kind == ModeKind::plunge) {
            r.plunge_decay_rate = mode.decay_rate;
            r.plunge_frequency_hz = mode.frequency_hz;
        } else {
            r.pitch_decay_rate = mode.decay_rate;
            r.pitch_frequency_hz = mode.frequency_hz;
        }
    }
    return r;
}

} // namespace wakesweep::model
