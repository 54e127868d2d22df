#pragma once
// Linear gust references: Sears' function and Kussner's function (docs/model.md, "Gusts").
//
// Sears' function referenced to the midchord (the gust's phase taken at the midchord):
//   S(k) = [J0(k) - i J1(k)] C(k) + i J1(k),   k = omega b / u = pi l / lambda,
// lift per unit span L = pi rho l u w0 S(k) e^{i omega t} for a gust w0 e^{i omega t} at the
// midchord; referenced to the leading edge multiply by e^{-ik}.
// Kussner's function (lift of a sharp-edged gust whose front reaches the leading edge at
// s = 0, L = pi rho l u w0 psi(s), s = 2 u t / l), by the Fourier integral of Sears' function
// referenced to the leading edge (Bisplinghoff, Ashley & Halfman, Aeroelasticity, 1955,
// Sec. 5-7; references.md):
//   psi(s) = (2/pi) int_0^inf Re[S(k) e^{-ik}] sin(k s) / k dk,
// integrated by Simpson's rule to k = 400 with the tail's leading term
// Re[S e^{-ik}] ~ 1/(2 sqrt(pi k)) integrated exactly (Fresnel form). Measured against the
// exact table of references.md: below 1.1e-6 absolute for 0.25 <= s <= 50
// (the table's last digit); about 0.25 s per value on the EPYC.

#include <complex>

namespace wakesweep::model {

std::complex<double> sears_s(double k); // midchord reference [-]
double kussner_psi(double s);           // [-], 0 for s <= 0

} // namespace wakesweep::model
