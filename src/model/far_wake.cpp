#include "wakesweep/model/far_wake.hpp"

#include <algorithm>
#include <cmath>

namespace wakesweep::model {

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
            // Same sign only: the centroid is then a convex combination. Merging opposite
            // signs (at |G| weights, beyond 4 distances) was tried and rejected: it breaks
            // the first moment and moved the loads near flutter by 4 % RMS (docs/numerics.md).
            if (same_sign && dx * dx + dz * dz < s * s) {
                const double g = gc + gj;
                if (g != 0.0) {
                    x[c] = (gc * x[c] + gj * xj) / g;
                    z[c] = (gc * z[c] + gj * zj) / g;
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
