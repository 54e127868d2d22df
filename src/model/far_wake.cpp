#include "wakesweep/model/far_wake.hpp"

#include <algorithm>
#include <cmath>

namespace wakesweep::model {

std::size_t amalgamate_far_wake(double* x, double* z, double* gamma, std::size_t n,
                                std::complex<double> te, std::complex<double> e, double chord,
                                const FarWakeSpec& spec) {
    if (spec.distance <= 0.0 || n == 0) return n;
    const double D = spec.distance;
    const std::size_t skip = static_cast<std::size_t>(std::max(spec.skip, 0));
    auto xi_of = [&](double px, double pz) {
        return std::real((std::complex<double>(px, pz) - te) * std::conj(e)) / chord;
    };
    // Same sign (a zero circulation has both): the centroid is then a convex combination.
    auto same_sign = [](double a, double b) {
        return (a >= 0.0) == (b >= 0.0) || a == 0.0 || b == 0.0;
    };
    std::size_t w = 0; // next output slot
    for (std::size_t j = 0; j < n; ++j) {
        const double xj = x[j], zj = z[j], gj = gamma[j];
        const double xi = xi_of(xj, zj);
        if (xi > D && w > 0) {
            // The candidate: the nearest earlier output vortex of gj's sign, over at most
            // `skip` vortices of the opposite sign (skip 0: the neighbour alone). Merging
            // opposite signs (at |G| weights, beyond 4 distances) was tried and rejected: it
            // breaks the first moment and moved the loads near flutter by 4 % RMS
            // (docs/numerics.md).
            std::size_t c = w - 1;
            for (std::size_t k = 0; k < skip && c > 0 && !same_sign(gamma[c], gj); ++k) --c;
            const double gc = gamma[c];
            const double xi_c = xi_of(x[c], z[c]);
            const double xm = std::min(xi, xi_c);
            const double s = spec.spacing * chord * (xm / D) * (xm / D);
            const double dx = xj - x[c], dz = zj - z[c];
            if (xi_c > D && same_sign(gc, gj) && dx * dx + dz * dz < s * s) {
                const double g = gc + gj;
                if (g != 0.0) {
                    x[c] = (gc * x[c] + gj * xj) / g;
                    z[c] = (gc * z[c] + gj * zj) / g;
                } else { // both zero: no moment to keep
                    x[c] = 0.5 * (x[c] + xj), z[c] = 0.5 * (z[c] + zj);
                }
                gamma[c] = g;
                continue;
            }
        }
        x[w] = xj, z[w] = zj, gamma[w] = gj;
        ++w;
    }
    return w;
}

} // namespace wakesweep::model
