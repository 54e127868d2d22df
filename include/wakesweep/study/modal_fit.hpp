#pragma once
// Damped sinusoids in a time history (fit_damped_modes): the frequency and damping of the
// dominant mode in the study index, and the decay rate that the flutter search drives to zero.
//
// The model is
//   y(t) = c + sum_k A_k exp(-sigma_k tau) cos(omega_k tau + phi_k),  tau = t - t_ref,
// with t_ref the first sample of the analysis window; sigma > 0 decays, and the damping
// ratio is zeta = sigma / sqrt(sigma^2 + omega^2). Aperiodic terms (real poles) are modes
// with omega = 0 and phi in {0, pi}. Method: matrix pencil / LS-ESPRIT on a Hankel matrix
// (Hua & Sarkar, IEEE Trans. ASSP 38(5), 1990; Roy & Kailath, IEEE Trans. ASSP 37(7), 1989):
//   - long oversampled records are first decimated by block means of q samples (exact for
//     sums of exponentials: a block mean of e^{s t} is H(s) e^{s t_block} with
//     H(s) = (1/q) sum_{k<q} e^{s k dt}, so poles are unchanged, white noise stays white with
//     variance / q, and H is divided out of the amplitudes). q puts about 8 samples in the
//     shortest significant period (significant_bandwidth, spectrum.hpp) and at most
//     about max_fit_samples samples in the window;
//   - the pencil works on first differences d_j = y_{j+1} - y_j of the block means (they
//     annihilate the offset and keep the other poles): Y[i][j] = d[i + j] with L + 1 columns,
//     L = min(N/3, 100); the singular values of Y (square roots of the eigenvalues of Y^T Y)
//     give the order: the number M <= max_order of singular values above both noise_factor
//     times the noise plateau (median of those beyond max_order) and relative_threshold
//     times the largest; M = 0 gives status no_mode;
//   - the poles are the eigenvalues of the M x M shift matrix Phi solving V1 Phi = V2 in
//     least squares (V1, V2 = the M leading right singular vectors without the last / first
//     row), s = ln(z) / (q dt);
//   - c and the complex amplitudes follow from linear least squares with the poles fixed.
// Cost: O(N log 4096) for the periodogram, O(N) for the block means and the residual, plus
// O(L^3) for the (L+1)^2 eigenproblem: a 20 000-sample record takes about 2 ms of CPU (1 ms
// with max_frequency_hz given), whatever its length up to the decimation.

#include "wakesweep/study/signal.hpp"

#include <cstddef>
#include <optional>
#include <span>
#include <vector>

namespace wakesweep::study {

// Fewest samples in a window that fit_damped_modes accepts.
inline constexpr std::size_t k_min_fit_samples = 16;

// Ordering of modes: by amplitude at t_ref, or by mean square over the window (energy).
enum class ModeOrder { amplitude, mean_square };

struct DampedMode {
    double frequency_hz = 0.0;  // f = omega / (2 pi); 0 for an aperiodic term [Hz]
    double decay_rate = 0.0;    // sigma, positive = decaying [1/s]
    double damping_ratio = 0.0; // zeta = sigma / sqrt(sigma^2 + omega^2), in [-1, 1] [-]
    double amplitude = 0.0;     // A >= 0 at t_ref [signal unit]
    double phase = 0.0;         // phi at t_ref, in (-pi, pi] [rad]
    double mean_square = 0.0;   // mean over the window of the term's square, cross terms
                                // neglected: A^2/2 <e^{-2 sigma tau}> (A^2 <..> if aperiodic)
                                // [signal unit^2]
    bool oscillatory() const { return frequency_hz > 0.0; }
};

struct ModeFitOptions {
    double t_start = -k_signal_inf;     // analysis window start [s]
    double t_end = k_signal_inf;        // analysis window end (inclusive) [s]
    std::size_t max_order = 16;         // most poles kept (an oscillatory mode takes 2) [-]
    std::size_t fixed_order = 0;        // > 0: exactly this many poles (capped by the data) [-]
    double noise_factor = 3.0;          // kept singular values exceed this x noise plateau [-]
    double relative_threshold = 1e-7;   // ... and this x the largest singular value [-]
    double max_frequency_hz = 0.0;      // highest frequency of interest; 0: from the spectrum [Hz]
    std::size_t decimation = 0;         // fixed block-mean factor q; 0: automatic [-]
    std::size_t max_fit_samples = 1024; // automatic q keeps about this many samples at most [-]
    ModeOrder sort_by = ModeOrder::amplitude;             // order of ModeFit::modes
    NonFinitePolicy non_finite = NonFinitePolicy::reject; // NaN/inf in the window
};

struct ModeFit {
    FitStatus status = FitStatus::invalid_argument; // see FitStatus
    std::vector<DampedMode> modes; // oscillatory and aperiodic terms, sorted by sort_by, largest
                                   // first; empty unless ok
    double offset = k_signal_nan;  // c; also set for constant_signal and no_mode (the mean)
                                   // [signal unit]
    double t_ref = k_signal_nan;   // time origin of amplitudes and phases (window start) [s]
    double t_last = k_signal_nan;  // time of the last sample analysed [s]
    std::size_t samples = 0;       // samples analysed [-]
    std::size_t decimation = 0;    // block-mean factor q used [-]
    std::size_t order = 0;         // poles kept by the order selection (offset excluded) [-]
    double residual_rms = k_signal_nan; // rms of y - model over the samples analysed [signal unit]
    double signal_rms = k_signal_nan;   // rms of y - mean over the samples analysed [signal unit]
};

// Fits damped sinusoids to a uniformly sampled history (see above).
ModeFit fit_damped_modes(const UniformSignal& signal, const ModeFitOptions& options = {});

// The same for increasing, not necessarily uniform, times: resampled by resample_uniform first.
ModeFit fit_damped_modes(std::span<const double> times, std::span<const double> values,
                         const ModeFitOptions& options = {});

// Which modes dominant_mode and least_damped_mode consider.
struct ModeBand {
    double f_min_hz = 0.0;          // lowest frequency (inclusive) [Hz]
    double f_max_hz = k_signal_inf; // highest frequency (inclusive) [Hz]
    bool include_aperiodic = false; // also consider real poles (frequency 0, needs f_min_hz <= 0)
    ModeOrder by = ModeOrder::amplitude; // "largest" means largest amplitude or mean square
};

// The largest mode (by band.by) of a fit inside the band; nullopt when the fit is not ok or no
// mode lies in the band ("no mode").
std::optional<DampedMode> dominant_mode(const ModeFit& fit, const ModeBand& band = {});

// The mode with the smallest decay rate among those in the band whose size (band.by) is at
// least min_fraction of the dominant one's: what decides whether a response stops decaying when
// two modes are present. nullopt as for dominant_mode.
std::optional<DampedMode> least_damped_mode(const ModeFit& fit, const ModeBand& band = {},
                                            double min_fraction = 0.01);

} // namespace wakesweep::study
