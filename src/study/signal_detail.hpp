#pragma once
// What the signal analyses share (private to study): index conversions, the complex product,
// the analysis window with its preamble, and the equilibrated least squares.

#include "wakesweep/study/signal.hpp"

#include <Eigen/Dense>

#include <complex>
#include <cstddef>
#include <numbers>
#include <span>

namespace wakesweep::study::detail {

using cd = std::complex<double>;
using Index = Eigen::Index;

inline constexpr double k_two_pi = 2.0 * std::numbers::pi;

inline Index idx(std::size_t i) {
    return static_cast<Index>(i);
}
inline double to_d(std::size_t i) {
    return static_cast<double>(i);
}

// Complex product without the C99 Annex G NaN recovery (__muldc3) that std::complex's
// operator* calls at -O2; the operands here are finite.
inline cd mul(cd a, cd b) {
    return {a.real() * b.real() - a.imag() * b.imag(), a.real() * b.imag() + a.imag() * b.real()};
}

// Half-open index range [begin, end) of the samples with t in [t_start, t_end].
struct Window {
    std::size_t begin = 0;
    std::size_t end = 0;
    std::size_t size() const { return end - begin; }
};

// t0 and dt finite, dt > 0.
bool valid_signal(const UniformSignal& s);

// The samples with t in [t_start, t_end] (a window edge within 1e-9 sample of a sample
// includes it); empty for a NaN or reversed window.
Window select_window(const UniformSignal& s, double t_start, double t_end);

// The preamble of every fit: invalid_argument for an invalid signal or options (`options_ok`
// false), then the samples with t in [t_start, t_end], non_finite when one of them is a NaN or
// infinity and the policy rejects it, or the window shortened to the samples before it.
struct FitWindow {
    FitStatus status = FitStatus::invalid_argument; // ok: `window` is the analysis window
    Window window;
};
FitWindow fit_window(const UniformSignal& s, bool options_ok, double t_start, double t_end,
                     NonFinitePolicy policy);

// Least squares with column equilibration and column-pivoting QR (rank-revealing, so nearly
// collinear columns, e.g. a slow real pole next to the offset, do not blow up).
Eigen::VectorXd solve_least_squares(Eigen::MatrixXd a, const Eigen::VectorXd& b);

} // namespace wakesweep::study::detail
