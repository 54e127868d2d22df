#pragma once
// Uniformly sampled time histories and what every analysis of them shares (spectrum.hpp,
// modal_fit.hpp, tail_fit.hpp): pure functions of the samples, no I/O, no printing, no
// exceptions for bad data (every result carries a status; scalar helpers return NaN when
// undefined).

#include <limits>
#include <span>
#include <vector>

namespace wakesweep::study {

inline constexpr double k_signal_nan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double k_signal_inf = std::numeric_limits<double>::infinity();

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

} // namespace wakesweep::study
