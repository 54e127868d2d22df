#include "wakesweep/model/far_wake.hpp"

#include <algorithm>
#include <cmath>

namespace wakesweep::model {

namespace {
// Beyond this many far-wake distances neighbours of opposite sign merge too, so that an
// oscillating wake (a sign change every half cycle) stays bounded as well.
constexpr double k_mixed_beyond = 4.0;
} // namespace

std::size_t amalgamate_far_wake(double* x, double* z, double* gamma, std::size_t n,
                                std::complex<double> te, std::complex<double> e, double chord,
                                const FarWakeSpec& spec) {
    if (spec.distance <= 0.0 || n == 0) return n;
    const double D = spec.distance;
    auto xi_of = [&](double px, double pz) {
        return std::real((std::complex<double>(px, pz) - te) * std::conj(e)) / chord;
    };
    std::size_t w = 0; // next output slot
    bool have = false; // whether slot w-1 is a far vortex that may absorb the next one
    double xi_c = 0.0; // its distance behind the edge [chords]
    for (std::size_t j = 0; j < n; ++j) {
        const double xj = x[j], zj = z[j], gj = gamma[j];
        const double xi = xi_of(xj, zj);
        if (xi > D && have) {
            const std::size_t c = w - 1;
            const double gc = gamma[c];
            const bool same_sign = (gc >= 0.0) == (gj >= 0.0) || gc == 0.0 || gj == 0.0;
            const double xm = std::min(xi, xi_c);
            const double s = spec.spacing * chord * (xm / D) * (xm / D);
            const double dx = xj - x[c], dz = zj - z[c];
            const bool mixed = xm > k_mixed_beyond * D; // opposite signs merge there too
            if ((same_sign || mixed) && dx * dx + dz * dz < s * s) {
                const double g = gc + gj;
                // Same sign: circulation weights (first moment kept); opposite signs: |G|
                // weights (a convex combination; the first moment changes by at most
                // |G_c G_j| / (|G_c| + |G_j|) |z_c - z_j|).
                const double wc = same_sign ? gc : std::abs(gc);
                const double wj = same_sign ? gj : std::abs(gj);
                if (wc + wj != 0.0) {
                    x[c] = (wc * x[c] + wj * xj) / (wc + wj);
                    z[c] = (wc * z[c] + wj * zj) / (wc + wj);
                } else { // both zero: no moment to keep
                    x[c] = 0.5 * (x[c] + xj), z[c] = 0.5 * (z[c] + zj);
                }
                gamma[c] = g;
                xi_c = xi_of(x[c], z[c]);
                continue;
            }
        }
        x[w] = xj, z[w] = zj, gamma[w] = gj;
        ++w;
        have = xi > D;
        xi_c = xi;
    }
    return w;
}

} // namespace wakesweep::model
