#include "wakesweep/study/cost.hpp"

#include "wakesweep/model/wake_sums.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

namespace wakesweep::study {

namespace {

// clang-format off
// Fitted (least squares in relative error) to the CPU time of `wakesweep case` runs on the
// 2-core AMD EPYC (Zen 5) development machine, 17 Dec 2026, native ISA (AVX-512), one kernel
// thread (solver.threads 1): the seed section on springs at 23 m/s, dt = 2 ms. The free-wake
// constants were re-fitted at 12:25 UTC (load 1) after the per-ISA per-vortex loops and the
// small-N wake_sums, to the direct and far-wake runs together (the far wake's 150-300
// vortices now cost less per vortex than a long full wake's). Measured [s] (model):
//   direct, full wake:  500 / 1000 / 3000 steps          0.092 / 0.318 / 5.44      (0.062 / 0.312 / 5.29)
//   far wake D = 5:     3 / 10 / 20 s (auto, skip 2)     0.113 / 0.316 / 0.601     (0.090 / 0.305 / 0.614)
//   far wake D = 10:    3 / 10 / 20 s (auto, skip 2)     0.180 / 0.599 / 1.203     (0.192 / 0.688 / 1.398)
//   fmm, full wake:     1000 / 4000 steps                0.82 / 13.9               (0.84 / 13.4; its
//                                                        per-step part fits below 0: none)
//   flat wake:          1000 / 4000 steps                0.60 / 19.8                (fitted exactly,
//                                                        before the re-fits)
// These direct and FMM fits cross at N ~ 3200 vortices (AVX-512); model::wake_fmm_preferred
// switches at 2300 (the AVX2 crossover). `plan` scales all of them by its probe or by
// finished cases.
constexpr double k_c0 = 2.0e-3;                 // start-up of a case [s]
constexpr double k_flat_per_vortex = 7.6e-7;    // per step and vortex, flat wake [s]
constexpr double k_flat_per_pair = 6.4e-10;     // per step and vortex pair, flat wake [s]
constexpr double k_per_vortex = 3.42e-7;        // per step and vortex, free wake, direct [s]
constexpr double k_per_pair = 4.16e-10;         // per step and vortex pair, free wake, direct [s]
constexpr double k_fmm_per_vortex = 1.68e-6;    // per step and vortex, FMM [s]
// The far wake's amalgamated part before the sign changes add to it, in D / spacing: the
// counts of the runs above (n_vortices at the end: 150, 205, 277 at 23 m/s, 353 at 10 m/s;
// model 156, 208, 283, 347).
constexpr double k_far_base = 0.5;
// With far_wake.skip > 0 same-sign vortices merge across the opposite ones, so the count is
// bounded: 145 / 152 / 154 at 3 / 10 / 20 s for D = 5 and 280 / 298 / 297 for D = 10 (same
// section, 23 m/s): about 0.85 D / spacing beyond the near wake, no growth.
constexpr double k_far_base_bounded = 0.85;
// clang-format on

bool uses_fmm(const model::CaseSpec& spec, double vortices) {
    switch (spec.solver.kernel) {
    case model::KernelKind::fmm:
        return true;
    case model::KernelKind::automatic:
        return model::wake_fmm_preferred(static_cast<std::size_t>(std::max(vortices, 0.0)));
    case model::KernelKind::direct:
    case model::KernelKind::reference:
        break;
    }
    return false;
}

// The cost of one step with N wake vortices [s], with the FMM or the direct sums.
double step_cost(const model::CaseSpec& spec, double n, bool fmm) {
    if (spec.solver.wake == model::WakeModel::flat)
        return k_flat_per_vortex * n + k_flat_per_pair * n * n;
    if (fmm) return k_fmm_per_vortex * n; // its per-step part fitted below 0 (above)
    return k_per_vortex * n + k_per_pair * n * n;
}

// Sign changes of the shed circulation come twice per cycle of the motion [1/s].
double sign_changes_per_second(const model::CaseSpec& spec) {
    const model::MotionSpec& m = spec.motion;
    if (m.type == model::MotionType::aeroelastic)
        return spec.section.f_z_hz + spec.section.f_alpha_hz; // 2 x their mean
    double f = 0.0;
    if (m.pitch.amplitude_deg != 0.0) f = std::max(f, std::abs(m.pitch.frequency_hz));
    if (m.plunge.amplitude != 0.0) f = std::max(f, std::abs(m.plunge.frequency_hz));
    return 2.0 * f;
}

// The far wake's pieces in steps: n_D (shed within D chords), and the steps after n_D from
// which the amalgamated part is at its bound a + 2 f t (before: every vortex beyond D kept
// while fewer than the bound). Infinite when the far wake is off.
struct FarWake {
    double near = std::numeric_limits<double>::infinity();
    double base = 0.0;                                     // a [vortices]
    double growth = 0.0;                                   // 2 f dt [vortices per step]
    double kept = std::numeric_limits<double>::infinity(); // steps beyond n_D before the bound
};

FarWake far_wake(const model::CaseSpec& spec) {
    FarWake w;
    const model::FarWakeSpec& fw = spec.solver.far_wake;
    const double u = std::abs(spec.flow.u_inf), dt = spec.solver.dt;
    if (!(fw.distance > 0.0) || !(u > 0.0) || !(dt > 0.0) || !(fw.spacing > 0.0)) return w;
    w.near = fw.distance * spec.section.chord / (u * dt);
    const bool bounded = fw.skip > 0;
    w.base = (bounded ? k_far_base_bounded : k_far_base) * fw.distance / fw.spacing;
    w.growth = bounded ? 0.0 : sign_changes_per_second(spec) * dt;
    if (fw.max_vortices > 0) // every vortex beyond D kept up to the budget, then the budget
        w.base = fw.max_vortices, w.growth = 0.0;
    // m = base + growth m: every vortex beyond D kept until then (growth < 1: fewer than one
    // sign change per step).
    w.kept = w.growth < 1.0 ? w.base / (1.0 - w.growth) : std::numeric_limits<double>::infinity();
    return w;
}

double vortices(const FarWake& w, double k) {
    if (k <= w.near) return k + 1.0;
    const double beyond = k - w.near;
    return w.near + 1.0 + std::min(beyond, w.base + w.growth * beyond);
}

// The smallest vortex count from which the auto rule takes the FMM (it is monotone in n).
double fmm_crossover() {
    static const double crossover = [] {
        std::size_t lo = 0, hi = std::size_t{1} << 40;
        if (!model::wake_fmm_preferred(hi)) return std::numeric_limits<double>::infinity();
        while (hi - lo > 1) {
            const std::size_t mid = lo + (hi - lo) / 2;
            (model::wake_fmm_preferred(mid) ? hi : lo) = mid;
        }
        return static_cast<double>(hi);
    }();
    return crossover;
}

} // namespace

std::int64_t expected_steps(const model::CaseSpec& spec) {
    const double n = step_count(spec);
    if (n >= 9.0e18) return std::numeric_limits<std::int64_t>::max(); // not an int64 overflow
    return static_cast<std::int64_t>(n);
}

double expected_vortices(const model::CaseSpec& spec, double steps) {
    return vortices(far_wake(spec), std::max(steps, 0.0));
}

double expected_cost_between(const model::CaseSpec& spec, double from, double to) {
    from = std::max(from, 0.0);
    if (!(to > from) || !std::isfinite(to)) return std::isfinite(to) ? 0.0 : to;
    // N is piecewise linear in the step and the step's cost quadratic in N within a regime, so
    // Simpson's rule between the breaks (far wake pieces, the auto crossover) is exact.
    const FarWake w = far_wake(spec);
    std::vector<double> breaks = {from, to, w.near, w.near + w.kept};
    if (spec.solver.kernel == model::KernelKind::automatic &&
        spec.solver.wake == model::WakeModel::free) {
        // Where N reaches the crossover on each linear piece (N increases with k).
        const double n = fmm_crossover();
        breaks.push_back(n - 1.0); // N = k + 1 up to n_D + kept
        if (w.growth > 0.0)
            breaks.push_back(w.near + w.kept + (n - vortices(w, w.near + w.kept)) / w.growth);
    }
    std::sort(breaks.begin(), breaks.end());
    double total = 0.0;
    double a = from;
    for (const double b : breaks) {
        if (!(b > a) || !std::isfinite(b)) continue;
        const double end = std::min(b, to);
        if (end <= a) break;
        const double mid = 0.5 * (a + end);
        const bool fmm = uses_fmm(spec, vortices(w, mid)); // one regime between the breaks
        total +=
            (end - a) / 6.0 *
            (step_cost(spec, vortices(w, a), fmm) + 4.0 * step_cost(spec, vortices(w, mid), fmm) +
             step_cost(spec, vortices(w, end), fmm));
        a = end;
        if (a >= to) break;
    }
    return total;
}

double expected_cost(const model::CaseSpec& spec) {
    return k_c0 + expected_cost_between(spec, 0.0, static_cast<double>(expected_steps(spec)));
}

double step_count(const model::CaseSpec& spec) {
    if (!(spec.solver.dt > 0.0) || !std::isfinite(spec.solver.t_end)) return 0.0;
    return std::round(spec.solver.t_end / spec.solver.dt);
}

double expected_memory(const model::CaseSpec& spec) {
    const double vortices = step_count(spec) + 3.0;
    constexpr double k_double = 8.0;
    double per_vortex = (9.0 + 20.0 + 3.0) * k_double;
    if (spec.solver.kernel != model::KernelKind::reference) per_vortex += 20.0 * k_double;
    const double rows = vortices / std::max(1, spec.output.history_every);
    return 16.0e6 + per_vortex * vortices + 4.0 * k_double * rows;
}

} // namespace wakesweep::study
