// Damped sinusoids by the matrix pencil (study/modal_fit.hpp): one named function per stage of
// fit_damped_modes, in the order of the method's description in the header.

#include "wakesweep/study/modal_fit.hpp"

#include "signal_detail.hpp"

#include "wakesweep/study/spectrum.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wakesweep::study {

namespace {

using detail::cd;
using detail::idx;
using detail::Index;
using detail::k_two_pi;
using detail::mul;
using detail::to_d;

constexpr std::size_t k_min_decimated_samples = 256; // automatic q keeps at least this many
constexpr std::size_t k_max_pencil = 100;            // largest pencil parameter L
constexpr double k_samples_per_period = 8.0;         // target after decimation
constexpr double k_min_samples_per_period = 3.0;     // never decimate below this

bool valid_options(const ModeFitOptions& o) {
    return !(o.noise_factor < 0.0 || o.relative_threshold < 0.0 || std::isnan(o.noise_factor) ||
             std::isnan(o.relative_threshold));
}

// Mean and rms about it of the window (fit.offset, fit.signal_rms); true when the window holds
// one value (to 1e-14 relative).
bool summarise_window(std::span<const double> y, ModeFit& fit) {
    const std::size_t n = y.size();
    const double mean = std::accumulate(y.begin(), y.end(), 0.0) / to_d(n);
    double var = 0.0, max_dev = 0.0;
    for (double v : y) {
        var += (v - mean) * (v - mean);
        max_dev = std::max(max_dev, std::abs(v - mean));
    }
    fit.signal_rms = std::sqrt(var / to_d(n));
    fit.offset = mean;
    return max_dev <= 1e-14 * std::abs(mean) || max_dev == 0.0;
}

// The block-mean factor q: about k_samples_per_period samples in the shortest significant
// period, at most about max_fit_samples samples, at least k_min_decimated_samples.
std::size_t choose_decimation(std::span<const double> y, double dt, const ModeFitOptions& o) {
    const std::size_t n = y.size();
    if (o.decimation > 0) return std::min(o.decimation, std::max<std::size_t>(1, n / 4));
    const std::size_t q_upper_count = std::max<std::size_t>(1, n / k_min_decimated_samples);
    if (q_upper_count <= 1) return 1;
    const double f_hi =
        o.max_frequency_hz > 0.0 ? o.max_frequency_hz : significant_bandwidth(y, dt);
    const std::size_t max_fit = std::max(o.max_fit_samples, k_min_decimated_samples);
    const std::size_t q_count = (n + max_fit - 1) / max_fit;
    std::size_t q_target = q_count;
    std::size_t q_upper = q_upper_count;
    if (f_hi > 0.0) {
        const double spp = 1.0 / (f_hi * dt); // samples per shortest period
        q_target = std::max(q_target, static_cast<std::size_t>(spp / k_samples_per_period));
        const double q_alias = std::floor(spp / k_min_samples_per_period);
        q_upper =
            std::min(q_upper, q_alias < 1.0 ? std::size_t{1} : static_cast<std::size_t>(q_alias));
    }
    return std::clamp<std::size_t>(q_target, 1, std::max<std::size_t>(1, q_upper));
}

// Means of the n / q whole blocks of q samples.
std::vector<double> block_means(std::span<const double> y, std::size_t q) {
    const std::size_t nd = y.size() / q;
    std::vector<double> x(nd);
    for (std::size_t j = 0; j < nd; ++j) {
        double sum = 0.0;
        for (std::size_t k = 0; k < q; ++k) sum += y[j * q + k];
        x[j] = sum / to_d(q);
    }
    return x;
}

// d_j = x_{j+1} - x_j: the differences annihilate the offset exactly and keep every other pole
// (amplitudes times z - 1), so no pole near z = 1 competes with the offset in the least squares
// of the amplitudes (with the mean removed instead, such a pole made the offset wrong by up to
// the oscillation amplitude at 40 dB SNR).
std::vector<double> first_differences(const std::vector<double>& x) {
    std::vector<double> d(x.size() - 1);
    for (std::size_t j = 0; j + 1 < x.size(); ++j) d[j] = x[j + 1] - x[j];
    return d;
}

// Gram matrix G = Y^T Y of the Hankel matrix Y[i][j] = x[i + j], i < n - L, j <= L, by the
// recurrence G[a+1][b+1] = G[a][b] - x[a] x[b] + x[n-L+a] x[n-L+b] (O(n L) instead of O(n L^2)).
Eigen::MatrixXd hankel_gram(const std::vector<double>& x, std::size_t l) {
    const std::size_t n = x.size();
    const std::size_t rows = n - l;
    Eigen::MatrixXd g(idx(l + 1), idx(l + 1));
    for (std::size_t b = 0; b <= l; ++b) {
        double sum = 0.0;
        for (std::size_t i = 0; i < rows; ++i) sum += x[i] * x[i + b];
        g(0, idx(b)) = sum;
    }
    for (std::size_t a = 0; a < l; ++a) {
        for (std::size_t b = a; b < l; ++b) {
            g(idx(a + 1), idx(b + 1)) = g(idx(a), idx(b)) - x[a] * x[b] + x[rows + a] * x[rows + b];
        }
    }
    for (std::size_t a = 0; a <= l; ++a) {
        for (std::size_t b = 0; b < a; ++b) g(idx(a), idx(b)) = g(idx(b), idx(a));
    }
    return g;
}

// The singular values of the Hankel matrix, descending: square roots of the eigenvalues of its
// Gram matrix (which Eigen sorts increasing).
std::vector<double> singular_values(const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& eig) {
    const Index cols = eig.eigenvalues().size();
    std::vector<double> sv(static_cast<std::size_t>(cols));
    for (Index i = 0; i < cols; ++i)
        sv[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, eig.eigenvalues()(cols - 1 - i)));
    return sv;
}

// The model order: fixed_order (capped), or the number of singular values above both
// noise_factor x the noise plateau (median of those beyond the cap) and relative_threshold x
// the largest.
std::size_t model_order(const std::vector<double>& sv, std::size_t order_cap,
                        const ModeFitOptions& options) {
    if (options.fixed_order > 0) return order_cap;
    double plateau = 0.0;
    if (sv.size() > order_cap + 1) {
        std::vector<double> tail(sv.begin() + idx(order_cap), sv.end());
        std::nth_element(tail.begin(), tail.begin() + idx(tail.size() / 2), tail.end());
        plateau = tail[tail.size() / 2];
    }
    const double threshold =
        std::max(options.noise_factor * plateau, options.relative_threshold * sv[0]);
    std::size_t order = 0;
    while (order < order_cap && sv[order] > threshold) ++order;
    return order;
}

struct Pole {
    cd z;         // per decimated sample
    cd s;         // continuous [1/s]
    bool complex; // a conjugate pair (this one with Im z > 0)
};

// The poles of the signal subspace (the `order` leading right singular vectors): eigenvalues
// of Phi from the shift invariance V1 Phi = V2 (least squares), one of each conjugate pair,
// without those that are not damped sinusoids resolved at this sampling or that merge with the
// offset. nullopt when the eigenproblem fails.
std::optional<std::vector<Pole>>
signal_poles(const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>& eig, std::size_t order,
             double dtq, double duration) {
    const Index cols = eig.eigenvalues().size();
    const Eigen::MatrixXd vs = eig.eigenvectors().rightCols(idx(order)).rowwise().reverse();
    const Eigen::MatrixXd v1 = vs.topRows(cols - 1);
    const Eigen::MatrixXd v2 = vs.bottomRows(cols - 1);
    const Eigen::MatrixXd phi = v1.colPivHouseholderQr().solve(v2);
    Eigen::EigenSolver<Eigen::MatrixXd> pencil(phi, false);
    if (pencil.info() != Eigen::Success) return std::nullopt;
    std::vector<Pole> poles;
    for (Index i = 0; i < pencil.eigenvalues().size(); ++i) {
        const cd z = pencil.eigenvalues()(i);
        if (!std::isfinite(z.real()) || !std::isfinite(z.imag())) continue;
        if (z.imag() < 0.0) continue; // the conjugate of a kept pole
        const bool pair = z.imag() > 0.0;
        if (!pair && z.real() <= 0.0) continue; // at the Nyquist frequency: not a damped sinusoid
        // Faster than e-fold per decimated sample: unresolved at this sampling, drop.
        if (std::abs(z) < std::exp(-1.0)) continue;
        const cd s = std::log(z) / dtq;
        // A real pole that is constant over the window merges with the offset.
        if (!pair && std::abs(s.real()) * duration < 1e-6) continue;
        poles.push_back({z, s, pair});
    }
    return poles;
}

// Linear least squares on the block means x for the offset c and the complex amplitudes b
// (model x_j = c + sum Re(b z^j)): the coefficients c, then per pole Re b and -Im b (a pair) or
// b (a real pole).
Eigen::VectorXd offset_and_amplitudes(const std::vector<double>& x,
                                      const std::vector<Pole>& poles) {
    std::size_t ncols = 1;
    for (const Pole& p : poles) ncols += p.complex ? 2 : 1;
    const std::size_t nd = x.size();
    Eigen::MatrixXd a(idx(nd), idx(ncols));
    a.col(0).setOnes();
    Index c = 1;
    for (const Pole& p : poles) {
        cd zj(1.0, 0.0);
        for (std::size_t j = 0; j < nd; ++j) {
            a(idx(j), c) = zj.real();
            if (p.complex) a(idx(j), c + 1) = zj.imag();
            zj = mul(zj, p.z);
        }
        c += p.complex ? 2 : 1;
    }
    const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(x.data(), idx(nd));
    return detail::solve_least_squares(a, rhs);
}

// The complex amplitude a = b / H(s) of each pole's term Re(a e^{s tau}) at full rate: the
// block mean's gain H(s) = (1/q) sum_{k<q} e^{s k dt} divided out.
std::vector<cd> full_rate_amplitudes(const Eigen::VectorXd& coef, const std::vector<Pole>& poles,
                                     double dt, std::size_t q) {
    std::vector<cd> amplitudes;
    Index c = 1;
    for (const Pole& p : poles) {
        cd b = p.complex ? cd(coef(c), -coef(c + 1)) : cd(coef(c), 0.0);
        cd h(0.0, 0.0), e(1.0, 0.0);
        const cd step = std::exp(p.s * dt);
        for (std::size_t k = 0; k < q; ++k) {
            h += e;
            e = mul(e, step);
        }
        h /= to_d(q);
        amplitudes.push_back(b / h);
        c += p.complex ? 2 : 1;
    }
    return amplitudes;
}

// Mean of e^{-2 sigma tau} over tau in [0, T].
double mean_exp_decay(double sigma, double duration) {
    const double x = 2.0 * sigma * duration;
    if (std::abs(x) < 1e-12) return 1.0;
    return -std::expm1(-x) / x;
}

// The mode of a pole and its amplitude over a window of `duration`.
DampedMode mode_of(const Pole& p, cd amp, double duration) {
    DampedMode m;
    const double omega = p.complex ? std::abs(p.s.imag()) : 0.0;
    m.frequency_hz = omega / k_two_pi;
    m.decay_rate = -p.s.real();
    const double mag = std::hypot(m.decay_rate, omega);
    m.damping_ratio = mag > 0.0 ? m.decay_rate / mag : 0.0;
    if (p.complex) {
        m.amplitude = std::abs(amp);
        m.phase = std::arg(amp);
    } else {
        const double real_amp = amp.real(); // imaginary part is exactly 0 (real pole)
        m.amplitude = std::abs(real_amp);
        m.phase = real_amp < 0.0 ? std::numbers::pi : 0.0;
    }
    m.mean_square = m.amplitude * m.amplitude * (p.complex ? 0.5 : 1.0) *
                    mean_exp_decay(m.decay_rate, duration);
    return m;
}

// rms of y - model over the full-rate samples (phasors advanced by e^{s dt}, re-synchronised
// every 1024 samples).
double residual_rms(std::span<const double> y, double offset, const std::vector<Pole>& poles,
                    const std::vector<cd>& amplitudes, double dt) {
    const std::size_t n = y.size();
    std::vector<cd> term(amplitudes);
    std::vector<cd> step(poles.size());
    for (std::size_t i = 0; i < poles.size(); ++i) step[i] = std::exp(poles[i].s * dt);
    double r2 = 0.0;
    for (std::size_t k = 0; k < n; ++k) {
        const bool sync = (k & 1023U) == 0 && k > 0;
        double model = offset;
        for (std::size_t i = 0; i < poles.size(); ++i) {
            if (sync) term[i] = amplitudes[i] * std::exp(poles[i].s * (dt * to_d(k)));
            model += term[i].real();
            term[i] = mul(term[i], step[i]);
        }
        r2 += (y[k] - model) * (y[k] - model);
    }
    return std::sqrt(r2 / to_d(n));
}

// The pencil and the amplitudes on the window y of a fit whose preamble passed: the stages
// after the decimation factor q (fit.decimation) is chosen.
void fit_pencil(std::span<const double> y, double dt, const ModeFitOptions& options, ModeFit& fit) {
    const std::size_t q = fit.decimation;
    const std::vector<double> x = block_means(y, q);
    const std::vector<double> d = first_differences(x);
    const std::size_t np = d.size();
    // Pencil parameter and order bound: rows np - L and columns L + 1 both exceed the order.
    const std::size_t l = std::clamp<std::size_t>(np / 3, 2, k_max_pencil);
    const std::size_t order_cap = std::min(
        {options.fixed_order > 0 ? options.fixed_order : options.max_order, l - 1, np - l - 1});
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hankel_gram(d, l));
    if (eig.info() != Eigen::Success) {
        fit.status = FitStatus::no_mode;
        return;
    }
    fit.order = model_order(singular_values(eig), order_cap, options);
    const double duration = dt * to_d(y.size() - 1);
    const std::optional<std::vector<Pole>> poles =
        fit.order == 0 ? std::nullopt : signal_poles(eig, fit.order, dt * to_d(q), duration);
    if (!poles) {
        fit.status = FitStatus::no_mode;
        fit.residual_rms = fit.signal_rms;
        return;
    }
    const Eigen::VectorXd coef = offset_and_amplitudes(x, *poles);
    fit.offset = coef(0);
    const std::vector<cd> amplitudes = full_rate_amplitudes(coef, *poles, dt, q);
    for (std::size_t i = 0; i < poles->size(); ++i)
        fit.modes.push_back(mode_of((*poles)[i], amplitudes[i], duration));
    fit.residual_rms = residual_rms(y, fit.offset, *poles, amplitudes, dt);
    std::stable_sort(fit.modes.begin(), fit.modes.end(),
                     [by = options.sort_by](const DampedMode& a, const DampedMode& b) {
                         return by == ModeOrder::amplitude ? a.amplitude > b.amplitude
                                                           : a.mean_square > b.mean_square;
                     });
    fit.status = fit.modes.empty() ? FitStatus::no_mode : FitStatus::ok;
}

double size_of(const DampedMode& m, ModeOrder by) {
    return by == ModeOrder::amplitude ? m.amplitude : m.mean_square;
}

bool in_band(const DampedMode& m, const ModeBand& band) {
    if (!m.oscillatory() && !band.include_aperiodic) return false;
    return m.frequency_hz >= band.f_min_hz && m.frequency_hz <= band.f_max_hz;
}

} // namespace

ModeFit fit_damped_modes(const UniformSignal& signal, const ModeFitOptions& options) {
    ModeFit fit;
    const detail::FitWindow fw = detail::fit_window(signal, valid_options(options), options.t_start,
                                                    options.t_end, options.non_finite);
    fit.status = fw.status;
    if (fw.status != FitStatus::ok) return fit;
    const std::size_t n = fw.window.size();
    fit.samples = n;
    if (n < k_min_fit_samples) {
        fit.status = FitStatus::too_few_samples;
        return fit;
    }
    const std::span<const double> y = signal.values.subspan(fw.window.begin, n);
    fit.t_ref = signal.t0 + signal.dt * to_d(fw.window.begin);
    fit.t_last = fit.t_ref + signal.dt * to_d(n - 1);
    if (summarise_window(y, fit)) {
        fit.status = FitStatus::constant_signal;
        fit.residual_rms = fit.signal_rms;
        return fit;
    }
    fit.decimation = choose_decimation(y, signal.dt, options);
    fit_pencil(y, signal.dt, options, fit);
    return fit;
}

ModeFit fit_damped_modes(std::span<const double> times, std::span<const double> values,
                         const ModeFitOptions& options) {
    const ResampledSignal r = resample_uniform(times, values);
    if (r.status != FitStatus::ok) {
        ModeFit fit;
        fit.status = r.status;
        fit.samples = values.size();
        return fit;
    }
    return fit_damped_modes(r.view(), options);
}

std::optional<DampedMode> dominant_mode(const ModeFit& fit, const ModeBand& band) {
    if (fit.status != FitStatus::ok) return std::nullopt;
    std::optional<DampedMode> best;
    for (const DampedMode& m : fit.modes) {
        if (!in_band(m, band)) continue;
        if (!best || size_of(m, band.by) > size_of(*best, band.by)) best = m;
    }
    return best;
}

std::optional<DampedMode> least_damped_mode(const ModeFit& fit, const ModeBand& band,
                                            double min_fraction) {
    const std::optional<DampedMode> dominant = dominant_mode(fit, band);
    if (!dominant) return std::nullopt;
    const double floor = min_fraction * size_of(*dominant, band.by);
    std::optional<DampedMode> best;
    for (const DampedMode& m : fit.modes) {
        if (!in_band(m, band) || size_of(m, band.by) < floor) continue;
        if (!best || m.decay_rate < best->decay_rate) best = m;
    }
    return best;
}

} // namespace wakesweep::study
