#pragma once
// Steady values of a time history: fit_inverse_tail fits y = c0 + c1/tau + ... + cp/tau^p
// (tau = t - t_origin) over the late part of a slowly converging history (Wagner's function
// approaches 1 like 1 - 2/s; Wagner, ZAMM 5, 1925); plus the final value, the mean over the last
// window and the peak |y - y_ref|.

#include "wakesweep/study/signal.hpp"

#include <cstddef>
#include <vector>

namespace wakesweep::study {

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

// Least-squares fit of c0 + sum_{k=1..p} c_k / tau^k (see above).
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

} // namespace wakesweep::study
