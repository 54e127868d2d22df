#pragma once
// The bandwidth of a record from its Welch periodogram (Welch, IEEE Trans. Audio Electroacoust.
// 15(2), 1967): what decides how far fit_damped_modes (modal_fit.hpp) may decimate a long,
// oversampled record.

#include <cstddef>
#include <span>

namespace wakesweep::study {

// Longest Welch segment: a record of n samples is cut into Hann-windowed segments of
// m = min(2^k >= n, k_welch_segment) samples, half overlapping, whose periodograms are averaged
// (segments keep the FFT in cache: a 20 000-sample record costs a third of one padded
// 32 768-point transform).
inline constexpr std::size_t k_welch_segment = 4096;

// Highest frequency [Hz] of a significant peak of the Welch periodogram of y (mean removed,
// segments as above): a local maximum above 30 x the median bin (a white-noise bin is
// exponentially distributed or, averaged, narrower: P(bin > 30 median) <= 2^-30) and above
// 1e-8 x the largest. 0 when nothing is significant. y needs at least 2 samples, dt > 0.
// Cost O(n log m): each segment is one complex FFT of size m/2.
double significant_bandwidth(std::span<const double> y, double dt);

} // namespace wakesweep::study
