#pragma once
// Modified Bessel functions of order 0 and 1 and complex argument, for Theodorsen's function
// C(p) = K1(p) / (K0(p) + K1(p)) at complex reduced frequency p = g + ik (theodorsen.hpp).
//
// K_nu(z), principal branch (cut along the negative real axis), three methods by region:
//   - power series, Abramowitz & Stegun 9.6.13 (K0) and 9.6.11 with n = 1 (K1), with
//     I0, I1 from 9.6.10, where |z| <= 2 or |z| + Re z <= 3.5 (the series' cancellation
//     error grows like exp(|z| + Re z), so it stays exact in the left half plane);
//   - Steed's continued fraction CF2 with Temme's normalisation (Numerical Recipes, 3rd ed.,
//     Sec. 6.6, routine bessik; Thompson & Barnett, Comput. Phys. Commun. 47 (1987) 245 for
//     complex z) for the rest of 2 < |z| < 17;
//   - the asymptotic expansion A&S 9.7.2 for |z| >= 17, where its smallest term is below
//     1e-16 (a series plus asymptotics alone leaves a gap 7 < |z| < 17 in double precision,
//     hence CF2 in between).
// Measured against mpmath (30 digits) on a polar grid 1e-3 <= |z| <= 300, |arg z| <= 3 pi / 4:
// relative error below 5e-15 everywhere. Usable (less accurate at |z| > 17) up to the cut.

#include <complex>

namespace wakesweep::model {

struct BesselK01 {
    std::complex<double> k0; // K0(z) [-]
    std::complex<double> k1; // K1(z) [-]
};

struct BesselI01 {
    std::complex<double> i0; // I0(z) [-]
    std::complex<double> i1; // I1(z) [-]
};

// K0(z) and K1(z) together (Theodorsen's function needs both; the methods give both at once).
// z != 0; z on the negative real axis takes the branch of arg z = +pi unless Im z = -0.0.
BesselK01 bessel_k01(std::complex<double> z);
std::complex<double> bessel_k0(std::complex<double> z);
std::complex<double> bessel_k1(std::complex<double> z);

// I0(z) and I1(z) by the power series A&S 9.6.10 (entire functions, no branch). Relative error
// about 1e-16 * exp(|z| - |Re z|): exact on the real axis, meant for |z| <= 20 (a tool for
// the Wronskian check and the real-axis branch-cut integral of the Wagner function).
BesselI01 bessel_i01(std::complex<double> z);

} // namespace wakesweep::model
