// Signal analysis: damped-sinusoid fit (matrix pencil), envelope decay, steady values, flutter
// onset interpolation. Formulas and references in include/wakesweep/study/signal_analysis.hpp.

#include "wakesweep/study/signal_analysis.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <numeric>

namespace wakesweep::study {

namespace {

using cd = std::complex<double>;
using Index = Eigen::Index;

constexpr double k_two_pi = 2.0 * std::numbers::pi;
constexpr std::size_t k_min_decimated_samples = 256; // automatic q keeps at least this many
constexpr std::size_t k_max_pencil = 100;            // largest pencil parameter L
constexpr double k_samples_per_period = 8.0;         // target after decimation
constexpr double k_min_samples_per_period = 3.0;     // never decimate below this
constexpr double k_spectrum_floor_factor = 30.0;     // periodogram peak vs median (chi^2_2 tail)
constexpr double k_spectrum_relative = 1e-8;         // periodogram peak vs largest
constexpr std::size_t k_welch_segment = 4096;        // periodogram segment length

Index idx(std::size_t i) {
    return static_cast<Index>(i);
}
double to_d(std::size_t i) {
    return static_cast<double>(i);
}

// Half-open index range [begin, end) of the samples with t in [t_start, t_end].
struct Window {
    std::size_t begin = 0;
    std::size_t end = 0;
    std::size_t size() const { return end - begin; }
};

bool valid_signal(const UniformSignal& s) {
    return std::isfinite(s.t0) && std::isfinite(s.dt) && s.dt > 0.0;
}

Window select_window(const UniformSignal& s, double t_start, double t_end) {
    const std::size_t n = s.values.size();
    Window w{0, n};
    if (n == 0 || std::isnan(t_start) || std::isnan(t_end) || t_end < t_start) return {0, 0};
    const double slack = 1e-9; // in samples: a window edge on a sample includes it
    if (t_start > s.t0) {
        const double first = std::ceil((t_start - s.t0) / s.dt - slack);
        w.begin = first >= to_d(n) ? n : static_cast<std::size_t>(first);
    }
    const double t_last = s.t0 + s.dt * to_d(n - 1);
    if (t_end < t_last) {
        const double last = std::floor((t_end - s.t0) / s.dt + slack);
        w.end = last < 0.0 ? 0 : std::min(n, static_cast<std::size_t>(last) + 1);
    }
    if (w.end < w.begin) w.end = w.begin;
    return w;
}

// Applies the non-finite policy: returns false (reject) or shortens the window (truncate).
bool apply_non_finite_policy(std::span<const double> y, Window& w, NonFinitePolicy policy) {
    for (std::size_t i = w.begin; i < w.end; ++i) {
        if (!std::isfinite(y[i])) {
            if (policy == NonFinitePolicy::reject) return false;
            w.end = i;
            return true;
        }
    }
    return true;
}

// Complex product without the C99 Annex G NaN recovery (__muldc3) that std::complex's
// operator* calls at -O2; the operands here are finite.
inline cd mul(cd a, cd b) {
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// e^{-2 pi i k / m} for k = 0..count-1, by rotation re-synchronised with a direct evaluation
// every 32 steps (round-off ~32 eps, far below what the periodogram needs).
std::vector<cd> twiddles(std::size_t m, std::size_t count) {
    std::vector<cd> tw(count);
    const double ang = -k_two_pi / to_d(m);
    const cd step = std::polar(1.0, ang);
    for (std::size_t k = 0; k < count; ++k) {
        tw[k] = (k % 32 == 0) ? std::polar(1.0, ang * to_d(k)) : mul(tw[k - 1], step);
    }
    return tw;
}

// In-place iterative radix-2 FFT of size n (a power of two), sign -1; tw[k * stride] must be
// e^{-2 pi i k / n}.
void fft(std::vector<cd>& a, const std::vector<cd>& tw, std::size_t tw_stride) {
    const std::size_t n = a.size();
    for (std::size_t i = 1, j = 0; i < n; ++i) {
        std::size_t bit = n >> 1;
        for (; j & bit; bit >>= 1) j ^= bit;
        j ^= bit;
        if (i < j) std::swap(a[i], a[j]);
    }
    for (std::size_t len = 2; len <= n; len <<= 1) {
        const std::size_t half = len / 2;
        const std::size_t stride = tw_stride * (n / len);
        for (std::size_t i = 0; i < n; i += len) {
            for (std::size_t k = 0; k < half; ++k) {
                const cd u = a[i + k];
                const cd v = mul(a[i + k + half], tw[k * stride]);
                a[i + k] = u + v;
                a[i + k + half] = u - v;
            }
        }
    }
}

// Highest frequency [Hz] of a significant peak of the Welch periodogram of y (mean removed;
// Hann-windowed segments of m = min(2^k >= n, k_welch_segment) samples, half overlapping,
// periodograms averaged): a local maximum above k_spectrum_floor_factor x the median (a white
// noise bin is exponentially distributed or, averaged, narrower: P(bin > 30 median) <= 2^-30)
// and above k_spectrum_relative x the largest. 0 when nothing is significant. Each segment is one
// complex FFT of size m/2 (even samples real, odd imaginary) and the split
// X_k = E_k + e^{-2 pi i k/m} O_k. Segments keep the FFT in cache (a 20 000-sample record costs
// a third of one padded 32 768-point transform).
double significant_bandwidth(std::span<const double> y, double dt) {
    const std::size_t n = y.size();
    std::size_t m = 2;
    while (m < n && m < k_welch_segment) m <<= 1;
    const std::size_t h = m / 2;
    const std::size_t seg_len = std::min(n, m); // samples per segment (zero-padded to m)
    const std::size_t hop = seg_len / 2;
    const std::size_t segments = n <= seg_len ? 1 : 1 + (n - seg_len + hop - 1) / hop;
    const double mean = std::accumulate(y.begin(), y.end(), 0.0) / to_d(n);
    const std::vector<cd> tw = twiddles(m, h + 1); // e^{-2 pi i k/m}; the size-h FFT: stride 2
    // Hann weights 1/2 - 1/2 cos(2 pi (i + 1/2) / seg_len), cosines by rotation.
    std::vector<double> hann(seg_len);
    {
        const double ang = k_two_pi / to_d(seg_len);
        const cd step = std::polar(1.0, ang);
        cd w(1.0, 0.0);
        for (std::size_t i = 0; i < seg_len; ++i) {
            w = (i % 32 == 0) ? std::polar(1.0, ang * (to_d(i) + 0.5)) : mul(w, step);
            hann[i] = 0.5 - 0.5 * w.real();
        }
    }
    std::vector<double> p(h + 1, 0.0);
    std::vector<cd> z(h);
    for (std::size_t sgm = 0; sgm < segments; ++sgm) {
        // The last segment ends at the last sample (it may overlap its neighbour more).
        const std::size_t start = sgm + 1 == segments ? n - seg_len : sgm * hop;
        auto sample = [&](std::size_t i) {
            return i < seg_len ? hann[i] * (y[start + i] - mean) : 0.0;
        };
        for (std::size_t i = 0; i < h; ++i) z[i] = cd(sample(2 * i), sample(2 * i + 1));
        fft(z, tw, 2);
        for (std::size_t k = 0; k <= h; ++k) {
            const cd zk = z[k % h];
            const cd zc = std::conj(z[(h - k) % h]);
            const cd even = 0.5 * (zk + zc);
            const cd odd = cd(0.0, -0.5) * (zk - zc);
            p[k] += std::norm(even + mul(tw[k], odd));
        }
    }
    const std::size_t bins = p.size();
    std::vector<double> sorted(p.begin() + 1, p.end());
    std::nth_element(sorted.begin(), sorted.begin() + idx(sorted.size() / 2), sorted.end());
    const double median = sorted[sorted.size() / 2];
    const double pmax = *std::max_element(p.begin(), p.end());
    const double threshold = std::max(k_spectrum_floor_factor * median, k_spectrum_relative * pmax);
    for (std::size_t k = bins - 1; k >= 1; --k) {
        const bool local_max = p[k] >= p[k - 1] && (k + 1 >= bins || p[k] >= p[k + 1]);
        if (local_max && p[k] > threshold) return to_d(k) / (to_d(m) * dt);
    }
    return 0.0;
}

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

struct Pole {
    cd z;         // per decimated sample
    cd s;         // continuous [1/s]
    bool complex; // a conjugate pair (this one with Im z > 0)
};

// Model columns for real least squares: constant, then per pole Re/Im (pair) or the real pole.
// Evaluates sample j of column set; 'scale' normalises each column by its largest magnitude.
std::size_t column_count(const std::vector<Pole>& poles) {
    std::size_t c = 1;
    for (const Pole& p : poles) c += p.complex ? 2 : 1;
    return c;
}

void sort_modes(std::vector<DampedMode>& modes, ModeOrder by) {
    std::stable_sort(modes.begin(), modes.end(), [by](const DampedMode& a, const DampedMode& b) {
        return by == ModeOrder::amplitude ? a.amplitude > b.amplitude
                                          : a.mean_square > b.mean_square;
    });
}

double size_of(const DampedMode& m, ModeOrder by) {
    return by == ModeOrder::amplitude ? m.amplitude : m.mean_square;
}

bool in_band(const DampedMode& m, const ModeBand& band) {
    if (!m.oscillatory() && !band.include_aperiodic) return false;
    return m.frequency_hz >= band.f_min_hz && m.frequency_hz <= band.f_max_hz;
}

// Mean of e^{-2 sigma tau} over tau in [0, T].
double mean_exp_decay(double sigma, double duration) {
    const double x = 2.0 * sigma * duration;
    if (std::abs(x) < 1e-12) return 1.0;
    return -std::expm1(-x) / x;
}

// Least squares with column equilibration and column-pivoting QR (rank-revealing, so nearly
// collinear columns, e.g. a slow real pole next to the offset, do not blow up).
Eigen::VectorXd solve_least_squares(Eigen::MatrixXd a, const Eigen::VectorXd& b) {
    Eigen::VectorXd scale(a.cols());
    for (Index c = 0; c < a.cols(); ++c) {
        const double s = a.col(c).cwiseAbs().maxCoeff();
        scale(c) = (s > 0.0 && std::isfinite(s)) ? 1.0 / s : 0.0;
        a.col(c) *= scale(c);
    }
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(a);
    qr.setThreshold(1e-12);
    Eigen::VectorXd x = qr.solve(b);
    return x.cwiseProduct(scale);
}

} // namespace

const char* to_string(FitStatus status) {
    switch (status) {
    case FitStatus::ok:
        return "ok";
    case FitStatus::no_mode:
        return "no_mode";
    case FitStatus::constant_signal:
        return "constant_signal";
    case FitStatus::too_few_samples:
        return "too_few_samples";
    case FitStatus::non_finite:
        return "non_finite";
    case FitStatus::invalid_argument:
        return "invalid_argument";
    }
    return "invalid_argument";
}

const char* to_string(CrossingStatus status) {
    switch (status) {
    case CrossingStatus::found:
        return "found";
    case CrossingStatus::all_decaying:
        return "all_decaying";
    case CrossingStatus::growing_at_lowest:
        return "growing_at_lowest";
    case CrossingStatus::too_few_samples:
        return "too_few_samples";
    case CrossingStatus::invalid_input:
        return "invalid_input";
    }
    return "invalid_input";
}

ModeFit fit_damped_modes(const UniformSignal& signal, const ModeFitOptions& options) {
    ModeFit fit;
    if (!valid_signal(signal) || options.noise_factor < 0.0 || options.relative_threshold < 0.0 ||
        std::isnan(options.noise_factor) || std::isnan(options.relative_threshold)) {
        fit.status = FitStatus::invalid_argument;
        return fit;
    }
    Window w = select_window(signal, options.t_start, options.t_end);
    if (!apply_non_finite_policy(signal.values, w, options.non_finite)) {
        fit.status = FitStatus::non_finite;
        return fit;
    }
    const std::size_t n = w.size();
    fit.samples = n;
    if (n < k_min_fit_samples) {
        fit.status = FitStatus::too_few_samples;
        return fit;
    }
    const std::span<const double> y = signal.values.subspan(w.begin, n);
    const double dt = signal.dt;
    fit.t_ref = signal.t0 + dt * to_d(w.begin);
    fit.t_last = fit.t_ref + dt * to_d(n - 1);
    const double duration = dt * to_d(n - 1);

    const double mean = std::accumulate(y.begin(), y.end(), 0.0) / to_d(n);
    double var = 0.0, max_dev = 0.0;
    for (double v : y) {
        var += (v - mean) * (v - mean);
        max_dev = std::max(max_dev, std::abs(v - mean));
    }
    fit.signal_rms = std::sqrt(var / to_d(n));
    fit.offset = mean;
    if (max_dev <= 1e-14 * std::abs(mean) || max_dev == 0.0) {
        fit.status = FitStatus::constant_signal;
        fit.residual_rms = fit.signal_rms;
        return fit;
    }

    // Block means (decimation by q).
    const std::size_t q = choose_decimation(y, dt, options);
    fit.decimation = q;
    const std::size_t nd = n / q;
    std::vector<double> x(nd);
    for (std::size_t j = 0; j < nd; ++j) {
        double sum = 0.0;
        for (std::size_t k = 0; k < q; ++k) sum += y[j * q + k];
        x[j] = sum / to_d(q);
    }
    // The pencil sees first differences d_j = x_{j+1} - x_j: they annihilate the offset exactly
    // and keep every other pole (amplitudes times z - 1), so no pole near z = 1 competes with
    // the offset in the least squares below (with the mean removed instead, such a pole made
    // the offset wrong by up to the oscillation amplitude at 40 dB SNR).
    std::vector<double> xc(nd - 1);
    for (std::size_t j = 0; j + 1 < nd; ++j) xc[j] = x[j + 1] - x[j];
    const std::size_t np = xc.size();

    // Pencil parameter and order bound: rows np - L and columns L + 1 both exceed the order.
    const std::size_t l = std::clamp<std::size_t>(np / 3, 2, k_max_pencil);
    const std::size_t order_cap = std::min(
        {options.fixed_order > 0 ? options.fixed_order : options.max_order, l - 1, np - l - 1});
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(hankel_gram(xc, l));
    if (eig.info() != Eigen::Success) {
        fit.status = FitStatus::no_mode;
        return fit;
    }
    // Eigen sorts eigenvalues increasing; singular values descending = reversed.
    const Index cols = idx(l + 1);
    std::vector<double> sv(l + 1);
    for (Index i = 0; i < cols; ++i)
        sv[static_cast<std::size_t>(i)] = std::sqrt(std::max(0.0, eig.eigenvalues()(cols - 1 - i)));
    std::size_t order = 0;
    if (options.fixed_order > 0) {
        order = order_cap;
    } else {
        double plateau = 0.0;
        if (sv.size() > order_cap + 1) {
            std::vector<double> tail(sv.begin() + idx(order_cap), sv.end());
            std::nth_element(tail.begin(), tail.begin() + idx(tail.size() / 2), tail.end());
            plateau = tail[tail.size() / 2];
        }
        const double threshold =
            std::max(options.noise_factor * plateau, options.relative_threshold * sv[0]);
        while (order < order_cap && sv[order] > threshold) ++order;
    }
    fit.order = order;
    if (order == 0) {
        fit.status = FitStatus::no_mode;
        fit.residual_rms = fit.signal_rms;
        return fit;
    }

    // Shift invariance of the signal subspace: V1 Phi = V2 (least squares).
    const Eigen::MatrixXd vs = eig.eigenvectors().rightCols(idx(order)).rowwise().reverse();
    const Eigen::MatrixXd v1 = vs.topRows(cols - 1);
    const Eigen::MatrixXd v2 = vs.bottomRows(cols - 1);
    const Eigen::MatrixXd phi = v1.colPivHouseholderQr().solve(v2);
    Eigen::EigenSolver<Eigen::MatrixXd> pencil(phi, false);
    if (pencil.info() != Eigen::Success) {
        fit.status = FitStatus::no_mode;
        fit.residual_rms = fit.signal_rms;
        return fit;
    }
    const double dtq = dt * to_d(q);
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

    // Linear least squares on the block means for c and the complex amplitudes b (model
    // x_j = c + sum Re(b z^j)); a = b / H(s) undoes the block mean.
    const std::size_t ncols = column_count(poles);
    Eigen::MatrixXd a(idx(nd), idx(ncols));
    a.col(0).setOnes();
    {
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
    }
    const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(x.data(), idx(nd));
    const Eigen::VectorXd coef = solve_least_squares(a, rhs);
    fit.offset = coef(0);

    std::vector<cd> amplitudes; // complex a per pole, of the real term Re(a e^{s tau})
    {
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
    }

    for (std::size_t i = 0; i < poles.size(); ++i) {
        const Pole& p = poles[i];
        const cd amp = amplitudes[i];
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
        fit.modes.push_back(m);
    }

    // Residual over the full-rate samples (phasors advanced by e^{s dt}, re-synchronised every
    // 1024 samples).
    {
        std::vector<cd> term(amplitudes);
        std::vector<cd> step(poles.size());
        for (std::size_t i = 0; i < poles.size(); ++i) step[i] = std::exp(poles[i].s * dt);
        double r2 = 0.0;
        for (std::size_t k = 0; k < n; ++k) {
            const bool sync = (k & 1023U) == 0 && k > 0;
            double model = fit.offset;
            for (std::size_t i = 0; i < poles.size(); ++i) {
                if (sync) term[i] = amplitudes[i] * std::exp(poles[i].s * (dt * to_d(k)));
                model += term[i].real();
                term[i] = mul(term[i], step[i]);
            }
            r2 += (y[k] - model) * (y[k] - model);
        }
        fit.residual_rms = std::sqrt(r2 / to_d(n));
    }

    sort_modes(fit.modes, options.sort_by);
    fit.status = fit.modes.empty() ? FitStatus::no_mode : FitStatus::ok;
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

EnvelopeDecay fit_envelope_decay(const UniformSignal& signal, const EnvelopeOptions& options) {
    EnvelopeDecay out;
    if (!valid_signal(signal) || options.min_extrema < 3) {
        out.status = FitStatus::invalid_argument;
        return out;
    }
    Window w = select_window(signal, options.t_start, options.t_end);
    if (!apply_non_finite_policy(signal.values, w, options.non_finite)) {
        out.status = FitStatus::non_finite;
        return out;
    }
    const std::size_t n = w.size();
    if (n < k_min_fit_samples) {
        out.status = FitStatus::too_few_samples;
        return out;
    }
    const std::span<const double> y = signal.values.subspan(w.begin, n);
    const double dt = signal.dt;
    const auto [lo_it, hi_it] = std::minmax_element(y.begin(), y.end());
    const double range = *hi_it - *lo_it;
    if (range <= 1e-14 * std::max(std::abs(*hi_it), std::abs(*lo_it)) || range == 0.0) {
        out.status = FitStatus::constant_signal;
        out.offset = *lo_it;
        return out;
    }

    // Noise level from second differences (var(d2 n) = 6 var(n); smooth oversampled signals
    // contribute little): sigma_n = median|d2 y| / (0.6745 sqrt 6).
    std::vector<double> d2(n - 2);
    for (std::size_t i = 0; i + 2 < n; ++i) d2[i] = std::abs(y[i + 2] - 2.0 * y[i + 1] + y[i]);
    std::nth_element(d2.begin(), d2.begin() + idx(d2.size() / 2), d2.end());
    const double noise = d2[d2.size() / 2] / (0.6745 * std::sqrt(6.0));
    const double hysteresis = std::max(3.0 * noise, 1e-12 * range);

    double c = std::isfinite(options.offset) ? options.offset
                                             : std::accumulate(y.begin(), y.end(), 0.0) / to_d(n);

    struct Extremum {
        double t;     // [s] from t_ref
        double value; // y at the extremum
    };
    // Extrema between alternating excursions beyond c +- h; refined by a local quadratic.
    auto find_extrema = [&](double centre) {
        std::vector<std::size_t> at;
        int state = 0;
        std::size_t best = 0;
        for (std::size_t i = 0; i < n; ++i) {
            const double d = y[i] - centre;
            const int side = d > hysteresis ? 1 : (d < -hysteresis ? -1 : 0);
            if (side != 0 && side != state) {
                if (state != 0) at.push_back(best);
                state = side;
                best = i;
            } else if (state != 0) {
                if ((state > 0 && y[i] > y[best]) || (state < 0 && y[i] < y[best])) best = i;
            }
        }
        // The first excursion may start mid-lobe and the last is unfinished: drop both.
        if (!at.empty()) at.erase(at.begin());
        std::vector<Extremum> ex;
        if (at.size() < 2) return ex;
        const double spacing = to_d(at.back() - at.front()) / to_d(at.size() - 1);
        // Quadratic over +-P/8 (P = 2 spacing): cos(x) ~ 1 - x^2/2 to 1.6 % at x = pi/4, the
        // same relative bias at every extremum, so it cancels in the slope of ln|y - c|.
        const std::size_t half = std::max<std::size_t>(1, static_cast<std::size_t>(spacing / 4.0));
        for (std::size_t i : at) {
            if (i < half || i + half >= n) continue;
            Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
            Eigen::Vector3d atb = Eigen::Vector3d::Zero();
            for (std::size_t k = i - half; k <= i + half; ++k) {
                const double u = (to_d(k) - to_d(i)) / to_d(half);
                const Eigen::Vector3d row(1.0, u, u * u);
                ata += row * row.transpose();
                atb += row * y[k];
            }
            const Eigen::Vector3d p = ata.ldlt().solve(atb);
            double u = 0.0, v = y[i];
            if (p(2) != 0.0) {
                const double u_vertex = -p(1) / (2.0 * p(2));
                if (std::abs(u_vertex) <= 1.0) {
                    u = u_vertex;
                    v = p(0) + p(1) * u + p(2) * u * u;
                }
            }
            ex.push_back({dt * (to_d(i) + u * to_d(half)), v});
        }
        return ex;
    };

    std::vector<Extremum> ex = find_extrema(c);
    if (!std::isfinite(options.offset) && ex.size() >= 3) {
        // Centre line from triples: (y_{i-1} + 2 y_i + y_{i+1}) / 4 cancels a geometric envelope
        // to second order in the decrement. Median for robustness; then find extrema again.
        std::vector<double> mids;
        for (std::size_t i = 1; i + 1 < ex.size(); ++i)
            mids.push_back(0.25 * (ex[i - 1].value + 2.0 * ex[i].value + ex[i + 1].value));
        std::nth_element(mids.begin(), mids.begin() + idx(mids.size() / 2), mids.end());
        c = mids[mids.size() / 2];
        ex = find_extrema(c);
    }
    out.offset = c;
    // Keep extrema standing clear of the noise (|y - c| > 2 h); where the envelope sinks into
    // the noise some half cycles are missed, so each kept extremum gets its half-cycle number
    // from its spacing to the previous one (median spacing, parity from the sides of c).
    std::vector<Extremum> kept;
    for (const Extremum& e : ex) {
        if (std::abs(e.value - c) > 2.0 * hysteresis) kept.push_back(e);
    }
    out.extrema = kept.size();
    if (kept.size() < options.min_extrema) {
        out.status = FitStatus::no_mode;
        return out;
    }
    std::vector<double> gaps;
    for (std::size_t i = 1; i < kept.size(); ++i) gaps.push_back(kept[i].t - kept[i - 1].t);
    std::nth_element(gaps.begin(), gaps.begin() + idx(gaps.size() / 2), gaps.end());
    const double median_gap = gaps[gaps.size() / 2];
    std::vector<double> cycle(kept.size(), 0.0); // half-cycle number of each kept extremum
    for (std::size_t i = 1; i < kept.size(); ++i) {
        const double ratio = (kept[i].t - kept[i - 1].t) / median_gap;
        const bool same_side = (kept[i].value > c) == (kept[i - 1].value > c);
        double k = std::max(same_side ? 2.0 : 1.0, std::round(ratio));
        if ((std::fmod(k, 2.0) == 0.0) != same_side) k += (ratio > k || k < 2.0) ? 1.0 : -1.0;
        cycle[i] = cycle[i - 1] + k;
    }

    // Weighted least squares ln a_i = alpha - sigma t_i, weights a_i^2 (var(ln a) ~ (noise/a)^2).
    double sw = 0.0, st = 0.0, sl = 0.0;
    for (const Extremum& e : kept) {
        const double amp = std::abs(e.value - c);
        const double wt = amp * amp;
        sw += wt;
        st += wt * e.t;
        sl += wt * std::log(amp);
    }
    const double tm = st / sw, lm = sl / sw;
    double stt = 0.0, stl = 0.0;
    for (const Extremum& e : kept) {
        const double amp = std::abs(e.value - c);
        const double wt = amp * amp;
        stt += wt * (e.t - tm) * (e.t - tm);
        stl += wt * (e.t - tm) * (std::log(amp) - lm);
    }
    const double slope = stl / stt;
    double sse = 0.0;
    for (const Extremum& e : kept) {
        const double amp = std::abs(e.value - c);
        const double r = std::log(amp) - (lm + slope * (e.t - tm));
        sse += amp * amp * r * r;
    }
    const double dof = to_d(kept.size()) - 2.0;
    out.decay_rate = -slope;
    out.decay_rate_std_error = std::sqrt(sse / dof / stt);

    // Half period from the least-squares line t_i = t_0 + cycle_i T/2.
    double im = 0.0, tmean = 0.0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
        im += cycle[i];
        tmean += kept[i].t;
    }
    im /= to_d(kept.size());
    tmean /= to_d(kept.size());
    double sii = 0.0, sit = 0.0;
    for (std::size_t i = 0; i < kept.size(); ++i) {
        sii += (cycle[i] - im) * (cycle[i] - im);
        sit += (cycle[i] - im) * (kept[i].t - tmean);
    }
    const double half_period = sit / sii;
    out.frequency_hz = 1.0 / (2.0 * half_period);
    const double omega = k_two_pi * out.frequency_hz;
    out.damping_ratio = out.decay_rate / std::hypot(out.decay_rate, omega);
    out.log_decrement = out.decay_rate / out.frequency_hz;
    out.status = FitStatus::ok;
    return out;
}

InverseTailFit fit_inverse_tail(const UniformSignal& signal, const InverseTailOptions& options) {
    InverseTailFit out;
    if (!valid_signal(signal) || options.inverse_powers < 1 || options.inverse_powers > 3 ||
        !std::isfinite(options.time_origin)) {
        out.status = FitStatus::invalid_argument;
        return out;
    }
    Window w = select_window(signal, options.t_start, options.t_end);
    if (!apply_non_finite_policy(signal.values, w, options.non_finite)) {
        out.status = FitStatus::non_finite;
        return out;
    }
    // Only tau > 0.
    while (w.begin < w.end && signal.t0 + signal.dt * to_d(w.begin) - options.time_origin <= 0.0)
        ++w.begin;
    const std::size_t n = w.size();
    const auto p = static_cast<std::size_t>(options.inverse_powers);
    out.samples = n;
    if (n < p + 2) {
        out.status = FitStatus::too_few_samples;
        return out;
    }
    const std::span<const double> y = signal.values.subspan(w.begin, n);
    const auto [lo_it, hi_it] = std::minmax_element(y.begin(), y.end());
    if (*lo_it == *hi_it) {
        out.status = FitStatus::constant_signal;
        out.steady_value = *lo_it;
        out.coefficients.assign(p, 0.0);
        out.residual_rms = 0.0;
        return out;
    }
    Eigen::MatrixXd a(idx(n), idx(p + 1));
    Eigen::VectorXd b(idx(n));
    for (std::size_t i = 0; i < n; ++i) {
        const double tau = signal.t0 + signal.dt * to_d(w.begin + i) - options.time_origin;
        double v = 1.0;
        for (std::size_t k = 0; k <= p; ++k) {
            a(idx(i), idx(k)) = v;
            v /= tau;
        }
        b(idx(i)) = y[i];
    }
    const Eigen::VectorXd coef = solve_least_squares(a, b);
    out.steady_value = coef(0);
    out.coefficients.assign(coef.data() + 1, coef.data() + coef.size());
    out.residual_rms = std::sqrt((a * coef - b).squaredNorm() / to_d(n));
    out.status = FitStatus::ok;
    return out;
}

double final_value(const UniformSignal& signal) {
    return signal.values.empty() ? k_signal_nan : signal.values.back();
}

double tail_mean(const UniformSignal& signal, double window_length) {
    const std::size_t n = signal.values.size();
    if (n == 0 || !(window_length >= 0.0) || !valid_signal(signal)) return k_signal_nan;
    const double t_last = signal.t0 + signal.dt * to_d(n - 1);
    const Window w = select_window(signal, t_last - window_length, t_last);
    if (w.size() == 0) return k_signal_nan;
    double sum = 0.0;
    for (std::size_t i = w.begin; i < w.end; ++i) {
        if (!std::isfinite(signal.values[i])) return k_signal_nan;
        sum += signal.values[i];
    }
    return sum / to_d(w.size());
}

PeakDeviation peak_deviation(const UniformSignal& signal, double y_ref) {
    PeakDeviation out;
    if (signal.values.empty() || std::isnan(y_ref)) return out;
    double best = -1.0;
    std::size_t at = 0;
    for (std::size_t i = 0; i < signal.values.size(); ++i) {
        const double d = std::abs(signal.values[i] - y_ref);
        if (std::isnan(d)) return PeakDeviation{};
        if (d > best) {
            best = d;
            at = i;
        }
    }
    out.value = best;
    out.time = signal.t0 + signal.dt * to_d(at);
    return out;
}

ResampledSignal resample_uniform(std::span<const double> times, std::span<const double> values) {
    ResampledSignal out;
    const std::size_t n = times.size();
    if (n != values.size()) return out;
    if (n < 2) {
        out.status = FitStatus::too_few_samples;
        return out;
    }
    for (std::size_t i = 0; i < n; ++i) {
        if (!std::isfinite(times[i]) || (i > 0 && !(times[i] > times[i - 1]))) return out;
    }
    const double t0 = times.front();
    const double dt = (times.back() - t0) / to_d(n - 1);
    bool uniform = true;
    for (std::size_t i = 0; i < n && uniform; ++i)
        uniform = std::abs(times[i] - (t0 + dt * to_d(i))) <= 1e-9 * dt;
    out.t0 = t0;
    out.dt = dt;
    if (uniform) {
        out.values.assign(values.begin(), values.end());
        out.status = FitStatus::ok;
        return out;
    }
    out.values.resize(n);
    std::size_t j = 0; // times[j] <= t < times[j + 1]
    for (std::size_t i = 0; i < n; ++i) {
        const double t = i + 1 == n ? times.back() : t0 + dt * to_d(i);
        while (j + 2 < n && times[j + 1] <= t) ++j;
        // Lagrange cubic through the four samples around [j, j+1] (fewer at the ends).
        const std::size_t first = j == 0 ? 0 : std::min(j - 1, n >= 4 ? n - 4 : 0);
        const std::size_t count = std::min<std::size_t>(4, n);
        double v = 0.0;
        for (std::size_t a = first; a < first + count; ++a) {
            double basis = 1.0;
            for (std::size_t b = first; b < first + count; ++b) {
                if (b != a) basis *= (t - times[b]) / (times[a] - times[b]);
            }
            v += basis * values[a];
        }
        out.values[i] = v;
    }
    out.status = FitStatus::ok;
    return out;
}

DampingCrossing find_zero_damping(std::span<const DampingSample> samples) {
    DampingCrossing out;
    std::vector<DampingSample> s(samples.begin(), samples.end());
    for (const DampingSample& d : s) {
        if (!std::isfinite(d.speed) || !std::isfinite(d.decay_rate)) {
            out.status = CrossingStatus::invalid_input;
            return out;
        }
    }
    if (s.size() < 2) {
        out.status = s.size() == 1 && s[0].decay_rate <= 0.0 ? CrossingStatus::growing_at_lowest
                                                             : CrossingStatus::too_few_samples;
        if (s.size() == 1 && s[0].decay_rate <= 0.0) {
            out.speed_high = s[0].speed;
            out.decay_high = s[0].decay_rate;
        }
        return out;
    }
    std::sort(s.begin(), s.end(),
              [](const DampingSample& a, const DampingSample& b) { return a.speed < b.speed; });
    for (std::size_t i = 1; i < s.size(); ++i) {
        if (s[i].speed == s[i - 1].speed) {
            out.status = CrossingStatus::invalid_input;
            return out;
        }
    }
    if (s[0].decay_rate <= 0.0) {
        out.status = CrossingStatus::growing_at_lowest;
        out.speed_high = s[0].speed;
        out.decay_high = s[0].decay_rate;
        return out;
    }
    std::size_t hi = 1;
    while (hi < s.size() && s[hi].decay_rate > 0.0) ++hi;
    if (hi == s.size()) {
        out.status = CrossingStatus::all_decaying;
        out.speed_low = s.back().speed;
        out.decay_low = s.back().decay_rate;
        return out;
    }
    const std::size_t lo = hi - 1;
    const double u0 = s[lo].speed, u1 = s[hi].speed;
    const double g0 = s[lo].decay_rate, g1 = s[hi].decay_rate;
    out.status = CrossingStatus::found;
    out.speed_low = u0;
    out.speed_high = u1;
    out.decay_low = g0;
    out.decay_high = g1;
    double u = g1 == 0.0 ? u1 : u0 + (u1 - u0) * g0 / (g0 - g1); // secant
    // Quadratic through the bracket and its nearer neighbour; its zero in the bracket if any.
    std::optional<std::size_t> third;
    if (lo > 0 && hi + 1 < s.size())
        third = (u0 - s[lo - 1].speed) <= (s[hi + 1].speed - u1) ? lo - 1 : hi + 1;
    else if (lo > 0)
        third = lo - 1;
    else if (hi + 1 < s.size())
        third = hi + 1;
    if (third && g1 != 0.0) {
        const double u2 = s[*third].speed, g2 = s[*third].decay_rate;
        // Newton form g(u) = g0 + d01 (u - u0) + d012 (u - u0)(u - u1).
        const double d01 = (g1 - g0) / (u1 - u0);
        const double d12 = (g2 - g1) / (u2 - u1);
        const double d012 = (d12 - d01) / (u2 - u0);
        // In x = u - u0: d012 x^2 + (d01 - d012 (u1 - u0)) x + g0 = 0.
        const double qa = d012, qb = d01 - d012 * (u1 - u0), qc = g0;
        const double disc = qb * qb - 4.0 * qa * qc;
        if (qa != 0.0 && disc >= 0.0) {
            // Stable roots: x1 = -2c / (b + sign(b) sqrt(disc)), x2 = c / (a x1).
            const double sq = std::sqrt(disc);
            const double denom = qb + std::copysign(sq, qb);
            if (denom != 0.0) {
                const double x1 = -2.0 * qc / denom;
                const double x2 = qc / (qa * x1);
                for (double x : {x1, x2}) {
                    if (x >= 0.0 && x <= u1 - u0 && std::isfinite(x)) {
                        u = u0 + x;
                        break;
                    }
                }
            }
        }
    }
    out.speed = u;
    out.uncertainty = std::max(u - u0, u1 - u);
    const double f0 = s[lo].frequency_hz, f1 = s[hi].frequency_hz;
    if (std::isfinite(f0) && std::isfinite(f1))
        out.frequency_hz = f0 + (f1 - f0) * (u - u0) / (u1 - u0);
    else if (std::isfinite(f1))
        out.frequency_hz = f1;
    else if (std::isfinite(f0))
        out.frequency_hz = f0;
    return out;
}

double propose_next_speed(const DampingCrossing& crossing, double safeguard) {
    if (crossing.status != CrossingStatus::found || !(safeguard > 0.0) || !(safeguard <= 0.5))
        return k_signal_nan;
    const double u0 = crossing.speed_low, u1 = crossing.speed_high;
    const double g0 = crossing.decay_low, g1 = crossing.decay_high;
    const double width = u1 - u0;
    const double secant = u0 + width * g0 / (g0 - g1);
    return std::clamp(secant, u0 + safeguard * width, u1 - safeguard * width);
}

} // namespace wakesweep::study
