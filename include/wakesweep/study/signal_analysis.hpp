#pragma once
// Signal analysis of one case's time histories: the per-case metrics of the study index (steady
// and peak values, frequency and damping of the dominant mode) and the damping that the flutter
// search drives to zero. Pure functions of the samples: no I/O, no printing, no exceptions for
// bad data (every result carries a status; scalar helpers return NaN when undefined).
//
// 1. Damped sinusoids (fit_damped_modes). The model is
//      y(t) = c + sum_k A_k exp(-sigma_k tau) cos(omega_k tau + phi_k),  tau = t - t_ref,
//    with t_ref the first sample of the analysis window; sigma > 0 decays, and the damping
//    ratio is zeta = sigma / sqrt(sigma^2 + omega^2). Aperiodic terms (real poles) are modes
//    with omega = 0 and phi in {0, pi}. Method: matrix pencil / LS-ESPRIT on a Hankel matrix
//    (Hua & Sarkar, IEEE Trans. ASSP 38(5), 1990; Roy & Kailath, IEEE Trans. ASSP 37(7), 1989):
//      - long oversampled records are first decimated by block means of q samples (exact for
//        sums of exponentials: a block mean of e^{s t} is H(s) e^{s t_block} with
//        H(s) = (1/q) sum_{k<q} e^{s k dt}, so poles are unchanged, white noise stays white with
//        variance / q, and H is divided out of the amplitudes). q puts about 8 samples in the
//        shortest significant period (found from a Welch periodogram, Hann segments of 4096
//        samples: the highest local maximum above 30 x the median bin) and at most
//        about max_fit_samples samples in the window;
//      - the pencil works on first differences d_j = y_{j+1} - y_j of the block means (they
//        annihilate the offset and keep the other poles): Y[i][j] = d[i + j] with L + 1 columns,
//        L = min(N/3, 100); the singular values of Y (square roots of the eigenvalues of Y^T Y)
//        give the order: the number M <= max_order of singular values above both noise_factor
//        times the noise plateau (median of those beyond max_order) and relative_threshold
//        times the largest; M = 0 gives status no_mode;
//      - the poles are the eigenvalues of the M x M shift matrix Phi solving V1 Phi = V2 in
//        least squares (V1, V2 = the M leading right singular vectors without the last / first
//        row), s = ln(z) / (q dt);
//      - c and the complex amplitudes follow from linear least squares with the poles fixed.
//    Cost: O(N log 4096) for the periodogram, O(N) for the block means and the residual, plus
//    O(L^3) for the (L+1)^2 eigenproblem: a 20 000-sample record takes about 2 ms of CPU (1 ms
//    with max_frequency_hz given), whatever its length up to the decimation.
// 2. Envelope decay (fit_envelope_decay), a cross-check for one dominant oscillation: the
//    extrema of y - c (sub-sample by a local quadratic fit), then the weighted least-squares
//    line ln|y_i - c| = a - sigma t_i (logarithmic decrement delta = sigma T per period).
// 3. Steady values: fit_inverse_tail fits y = c0 + c1/tau + ... + cp/tau^p (tau = t - t_origin)
//    over the late part of a slowly converging history (Wagner's function approaches 1 like
//    1 - 2/s; Wagner, ZAMM 5, 1925); plus the final value, the mean over the last window and the
//    peak |y - y_ref|.
// 4. Flutter onset (find_zero_damping, propose_next_speed): the first speed at which the decay
//    rate of (speed, decay rate) samples crosses zero, interpolated inside its bracket, and a
//    safeguarded secant step for the bracketing driver.

#include <cstddef>
#include <limits>
#include <optional>
#include <span>
#include <vector>

namespace wakesweep::study {

inline constexpr double k_signal_nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double k_signal_inf = std::numeric_limits<double>::infinity();

// Fewest samples in a window that fit_damped_modes and fit_envelope_decay accept.
inline constexpr std::size_t k_min_fit_samples = 16;

// A uniformly sampled real time history (a view; the caller owns the samples).
struct UniformSignal {
    double t0 = 0.0;                // time of values[0] [s]
    double dt = 0.0;                // sampling interval, > 0 [s]
    std::span<const double> values; // samples [signal unit]
};

// Outcome of a fit. Never an exception: the fields of a result that is not `ok` are NaN or
// empty, except where a field's comment says otherwise.
enum class FitStatus {
    ok,               // fitted
    no_mode,          // valid data, but nothing above the noise plateau (e.g. white noise)
    constant_signal,  // the window holds one value (reported as the offset / steady value)
    too_few_samples,  // fewer samples in the window than the method needs
    non_finite,       // a NaN or infinity in the window (NonFinitePolicy::reject)
    invalid_argument, // dt <= 0 or not finite, times not increasing, sizes differ, bad option
};

const char* to_string(FitStatus status);

// What to do with a NaN or infinity in the analysis window.
enum class NonFinitePolicy {
    reject,   // status non_finite, nothing fitted
    truncate, // analyse the samples before the first non-finite one (a diverged run's growth)
};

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

// Fits damped sinusoids to a uniformly sampled history (see 1. above).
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

struct EnvelopeOptions {
    double t_start = -k_signal_inf; // analysis window start [s]
    double t_end = k_signal_inf;    // analysis window end (inclusive) [s]
    double offset = k_signal_nan;   // centre line c; NaN: estimated from the extrema [signal unit]
    std::size_t min_extrema = 4;    // fewest peaks + troughs for a fit (>= 3) [-]
    NonFinitePolicy non_finite = NonFinitePolicy::reject; // NaN/inf in the window
};

struct EnvelopeDecay {
    FitStatus status = FitStatus::invalid_argument; // no_mode: fewer than min_extrema extrema
    double decay_rate = k_signal_nan;               // sigma from the slope of ln|y_i - c| [1/s]
    double decay_rate_std_error = k_signal_nan;     // standard error of sigma from the fit [1/s]
    double frequency_hz = k_signal_nan;             // 1 / (2 x mean spacing of the extrema) [Hz]
    double damping_ratio = k_signal_nan;            // sigma / sqrt(sigma^2 + omega^2) [-]
    double log_decrement = k_signal_nan;            // delta = sigma / f, ln of the ratio of
                                                    // successive peaks one period apart [-]
    double offset = k_signal_nan;                   // centre line c used [signal unit]
    std::size_t extrema = 0;                        // peaks and troughs used [-]
};

// Decay (growth if negative) rate of the envelope of one dominant oscillation (see 2. above).
// Extrema are taken between crossings of c +- h, h = 3 x the noise level estimated from second
// differences, so noise does not create extrema; the first and last half cycles are dropped.
EnvelopeDecay fit_envelope_decay(const UniformSignal& signal, const EnvelopeOptions& options = {});

struct InverseTailOptions {
    double t_start = -k_signal_inf; // fit window start (the late part of the history) [s]
    double t_end = k_signal_inf;    // fit window end (inclusive) [s]
    double time_origin = 0.0;       // tau = t - time_origin (start of the motion) [s]
    int inverse_powers = 1;         // p in 1..3: terms c1/tau ... cp/tau^p [-]
    NonFinitePolicy non_finite = NonFinitePolicy::reject; // NaN/inf in the window
};

struct InverseTailFit {
    FitStatus status = FitStatus::invalid_argument; // too_few_samples: fewer than p + 2
    double steady_value = k_signal_nan;             // c0, the limit t -> infinity [signal unit]
    std::vector<double> coefficients;               // c1..cp [signal unit s^k]
    double residual_rms = k_signal_nan;             // rms of y - fit over the window [signal unit]
    std::size_t samples = 0;                        // samples fitted (only those with tau > 0) [-]
};

// Least-squares fit of c0 + sum_{k=1..p} c_k / tau^k (see 3. above).
InverseTailFit fit_inverse_tail(const UniformSignal& signal, const InverseTailOptions& options);

// Last sample (NaN if empty).
double final_value(const UniformSignal& signal);

// Mean of the samples with t >= t_last - window_length [signal unit]; NaN if empty, if
// window_length < 0 or if a sample in the window is not finite.
double tail_mean(const UniformSignal& signal, double window_length);

struct PeakDeviation {
    double value = k_signal_nan; // max |y - y_ref| [signal unit]
    double time = k_signal_nan;  // time of the first sample where it occurs [s]
};

// Largest |y - y_ref| over the whole signal; NaN (both fields) if empty or if a sample is NaN;
// an infinite sample gives value infinity.
PeakDeviation peak_deviation(const UniformSignal& signal, double y_ref);

// An increasing, possibly non-uniform, time series resampled on a uniform grid.
struct ResampledSignal {
    FitStatus status = FitStatus::invalid_argument; // ok, too_few_samples (< 2) or
                                                    // invalid_argument
    double t0 = k_signal_nan;                       // first time [s]
    double dt = k_signal_nan;                       // (t_last - t0) / (n - 1) [s]
    std::vector<double> values;                     // n samples [signal unit]
    UniformSignal view() const { return {t0, dt, values}; }
};

// Times within 1e-9 relative of a uniform grid are copied as they are; otherwise values are
// interpolated by the cubic through the four nearest samples. Non-finite values propagate.
ResampledSignal resample_uniform(std::span<const double> times, std::span<const double> values);

// One evaluation of the flutter search.
struct DampingSample {
    double speed = 0.0;                 // free-stream speed [m/s]
    double decay_rate = 0.0;            // sigma of the least-damped mode, > 0 decaying [1/s]
    double frequency_hz = k_signal_nan; // its frequency (NaN if unknown) [Hz]
};

enum class CrossingStatus {
    found,             // a bracket [speed_low, speed_high] with decaying / not decaying ends
    all_decaying,      // every sample decays: the onset is above the highest speed
    growing_at_lowest, // the lowest speed does not decay: the onset is below the lowest speed
    too_few_samples,   // fewer than 2 finite samples
    invalid_input,     // non-finite speed or decay rate, or a repeated speed
};

const char* to_string(CrossingStatus status);

struct DampingCrossing {
    CrossingStatus status = CrossingStatus::too_few_samples; // see CrossingStatus
    double speed = k_signal_nan;        // estimated speed of zero decay rate [m/s]
    double frequency_hz = k_signal_nan; // frequency interpolated at `speed` [Hz]
    double speed_low = k_signal_nan;    // highest sampled speed below the onset, decaying [m/s]
    double speed_high = k_signal_nan;   // lowest sampled speed at which the decay rate <= 0 [m/s]
    double decay_low = k_signal_nan;    // decay rate at speed_low [1/s]
    double decay_high = k_signal_nan;   // decay rate at speed_high [1/s]
    double uncertainty = k_signal_nan;  // max(speed - speed_low, speed_high - speed): bound on
                                        // the error if the decay rate is monotone in the bracket
                                        // [m/s]
};

// The first (lowest-speed) zero of the decay rate: samples are sorted by speed, the bracket is
// the first pair (decaying, not decaying), and the estimate is the zero of the quadratic through
// the bracket and its nearer neighbour when that zero lies in the bracket, else the secant.
// For all_decaying and growing_at_lowest, speed_low / speed_high hold the nearest sample.
DampingCrossing find_zero_damping(std::span<const DampingSample> samples);

// Next speed to evaluate inside a found bracket: the secant zero, kept at least
// safeguard x width away from both ends (so the bracket shrinks by a factor of at least
// 1 - safeguard per step, as in bisection with safeguard = 0.5). NaN unless status == found.
double propose_next_speed(const DampingCrossing& crossing, double safeguard = 0.1);

} // namespace wakesweep::study
