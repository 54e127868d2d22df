// The significant bandwidth of a record from its Welch periodogram (study/spectrum.hpp).

#include "wakesweep/study/spectrum.hpp"

#include "signal_detail.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

namespace wakesweep::study {

namespace {

using detail::cd;
using detail::idx;
using detail::k_two_pi;
using detail::mul;
using detail::to_d;

constexpr double k_spectrum_floor_factor = 30.0; // periodogram peak vs median (chi^2_2 tail)
constexpr double k_spectrum_relative = 1e-8;     // periodogram peak vs largest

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

// Hann weights 1/2 - 1/2 cos(2 pi (i + 1/2) / length), cosines by rotation.
std::vector<double> hann_window(std::size_t length) {
    std::vector<double> hann(length);
    const double ang = k_two_pi / to_d(length);
    const cd step = std::polar(1.0, ang);
    cd w(1.0, 0.0);
    for (std::size_t i = 0; i < length; ++i) {
        w = (i % 32 == 0) ? std::polar(1.0, ang * (to_d(i) + 0.5)) : mul(w, step);
        hann[i] = 0.5 - 0.5 * w.real();
    }
    return hann;
}

// The Welch periodogram (bins 0..m/2) of y about its mean, segments of at most m samples
// zero-padded to m. Each segment is one complex FFT of size m/2 (even samples real, odd
// imaginary) and the split X_k = E_k + e^{-2 pi i k/m} O_k.
std::vector<double> welch_periodogram(std::span<const double> y, std::size_t m) {
    const std::size_t n = y.size();
    const std::size_t h = m / 2;
    const std::size_t seg_len = std::min(n, m); // samples per segment (zero-padded to m)
    const std::size_t hop = seg_len / 2;
    const std::size_t segments = n <= seg_len ? 1 : 1 + (n - seg_len + hop - 1) / hop;
    const double mean = std::accumulate(y.begin(), y.end(), 0.0) / to_d(n);
    const std::vector<cd> tw = twiddles(m, h + 1); // e^{-2 pi i k/m}; the size-h FFT: stride 2
    const std::vector<double> hann = hann_window(seg_len);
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
    return p;
}

} // namespace

double significant_bandwidth(std::span<const double> y, double dt) {
    std::size_t m = 2;
    while (m < y.size() && m < k_welch_segment) m <<= 1;
    const std::vector<double> p = welch_periodogram(y, m);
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

} // namespace wakesweep::study
