#include "wakesweep/model/far_wake.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wakesweep::model {

namespace {

// Same sign (a zero circulation has both): the centroid is then a convex combination.
bool same_sign(double a, double b) {
    return (a >= 0.0) == (b >= 0.0) || a == 0.0 || b == 0.0;
}

// The candidate of a vortex of strength g stored after the vortices [0, w), w > 0: the nearest
// of them of its sign over at most `skip` of the opposite sign (skip 0: the neighbour alone);
// w when there is none. Merging opposite signs (at |G| weights, beyond 4 distances) was tried
// and rejected: it breaks the first moment and moved the loads near flutter by 4 % RMS
// (docs/numerics.md).
std::size_t candidate(const double* gamma, std::size_t w, double g, std::size_t skip) {
    std::size_t c = w - 1;
    for (std::size_t k = 0; k < skip && c > 0 && !same_sign(gamma[c], g); ++k) --c;
    return same_sign(gamma[c], g) ? c : w;
}

// Chords behind the trailing edge te along the unit free-stream direction e.
double xi_of(double x, double z, std::complex<double> te, std::complex<double> e, double chord) {
    return std::real((std::complex<double>(x, z) - te) * std::conj(e)) / chord;
}

// The circulation-weighted centroid of a and b (their midpoint when both are zero: no moment to
// keep).
std::complex<double> centroid(double ga, double xa, double za, double gb, double xb, double zb) {
    const double g = ga + gb;
    if (g != 0.0) return {(ga * xa + gb * xb) / g, (ga * za + gb * zb) / g};
    return {0.5 * (xa + xb), 0.5 * (za + zb)};
}

// Vortex b merged into a: the sum of the circulations at their centroid.
void merge_into(double* x, double* z, double* gamma, std::size_t a, double xb, double zb,
                double gb) {
    const std::complex<double> m = centroid(gamma[a], x[a], z[a], gb, xb, zb);
    x[a] = m.real(), z[a] = m.imag(), gamma[a] += gb;
}

// The budget (max_vortices > 0): while more than max_vortices vortices lie beyond D, merge the
// candidate pair (j, its candidate c, both beyond D) whose merge changes the far field least.
// Merging a and b at their centroid keeps the zeroth and first moments and changes the second,
// sum G (z - z0)^2, by G_a G_b / (G_a + G_b) (z_a - z_b)^2, whose velocity at the trailing edge
// falls like 1 / r^3 (r: from the edge to the centroid): the pair of least
//   e = |G_a G_b / (G_a + G_b)| |z_a - z_b|^2 / r^3
// goes first (ties: the older pair). One merge per vortex entering the far part, so O(n) per
// step.
std::size_t amalgamate_to_budget(double* x, double* z, double* gamma, std::size_t n,
                                 std::complex<double> te, std::complex<double> e, double chord,
                                 const FarWakeSpec& spec) {
    const double D = spec.distance;
    const std::size_t skip = static_cast<std::size_t>(std::max(spec.skip, 0));
    const std::size_t budget = static_cast<std::size_t>(spec.max_vortices);
    auto beyond = [&](std::size_t j) { return xi_of(x[j], z[j], te, e, chord) > D; };
    std::size_t far = 0;
    for (std::size_t j = 0; j < n; ++j) far += beyond(j) ? 1 : 0;
    while (far > budget) {
        std::size_t best = n, best_c = n;
        double e_best = std::numeric_limits<double>::infinity();
        for (std::size_t j = 1; j < n; ++j) {
            if (!beyond(j)) continue;
            const std::size_t c = candidate(gamma, j, gamma[j], skip);
            if (c == j || !beyond(c)) continue;
            const double ga = gamma[c], gb = gamma[j], g = ga + gb;
            const double dx = x[j] - x[c], dz = z[j] - z[c];
            const double reduced = g != 0.0 ? std::abs(ga * gb / g) : 0.0;
            const double r = std::abs(centroid(ga, x[c], z[c], gb, x[j], z[j]) - te);
            const double err = reduced * (dx * dx + dz * dz) / (r * r * r);
            if (err < e_best) e_best = err, best = j, best_c = c;
        }
        if (best == n) break; // no pair of one sign beyond D (e.g. skip 0 across sign changes)
        merge_into(x, z, gamma, best_c, x[best], z[best], gamma[best]);
        std::copy(x + best + 1, x + n, x + best);
        std::copy(z + best + 1, z + n, z + best);
        std::copy(gamma + best + 1, gamma + n, gamma + best);
        --n, --far;
    }
    return n;
}

} // namespace

std::size_t amalgamate_far_wake(double* x, double* z, double* gamma, std::size_t n,
                                std::complex<double> te, std::complex<double> e, double chord,
                                const FarWakeSpec& spec) {
    if (spec.distance <= 0.0 || n == 0) return n;
    if (spec.max_vortices > 0) return amalgamate_to_budget(x, z, gamma, n, te, e, chord, spec);
    const double D = spec.distance;
    const std::size_t skip = static_cast<std::size_t>(std::max(spec.skip, 0));
    std::size_t w = 0; // next output slot
    for (std::size_t j = 0; j < n; ++j) {
        const double xj = x[j], zj = z[j], gj = gamma[j];
        const double xi = xi_of(xj, zj, te, e, chord);
        const std::size_t c = xi > D && w > 0 ? candidate(gamma, w, gj, skip) : w;
        if (c < w) {
            const double xi_c = xi_of(x[c], z[c], te, e, chord);
            const double xm = std::min(xi, xi_c);
            const double s = spec.spacing * chord * (xm / D) * (xm / D);
            const double dx = xj - x[c], dz = zj - z[c];
            if (xi_c > D && dx * dx + dz * dz < s * s) {
                merge_into(x, z, gamma, c, xj, zj, gj);
                continue;
            }
        }
        x[w] = xj, z[w] = zj, gamma[w] = gj;
        ++w;
    }
    return w;
}

} // namespace wakesweep::model
