#pragma once
// Wagner's function phi(s): the circulatory lift of a flat plate after a sudden start (or a
// step in angle of attack), relative to its steady value, against the distance travelled in
// semichords s = 2 U t / l (Wagner 1925; Bisplinghoff, Ashley & Halfman, Aeroelasticity,
// 1955, ch. 5). It is the indicial function whose Laplace transform in s is C(p)/p, with
// Theodorsen's C (theodorsen.hpp). phi(0) = 1/2, phi'(0) = 1/8, phi(s) ~ 1 - 1/s as s -> inf.
//
// Two exact evaluations from C, which agree to 1e-15 for s <= 100 (tests/unit/test_wagner.cpp):
//
//  - wagner_phi: the Bromwich integral of C(p)/p e^{ps} wrapped onto the branch cut of C
//    (the negative real p axis; equivalently the Fourier integral below with its contour
//    turned to k = i x). With K_nu(x e^{i pi}) = e^{-i nu pi} K_nu(x) - i pi I_nu(x)
//    (A&S 9.6.31) and the Wronskian I0 K1 + I1 K0 = 1/x (A&S 9.6.15),
//      phi(s) = 1 - int_0^inf e^{-x s} dx / (x^2 [(K0(x) - K1(x))^2 + pi^2 (I0(x) + I1(x))^2]),
//    a smooth, positive, exponentially decaying integrand, integrated by adaptive
//    Gauss-Kronrod (7/15). 0.1 to 0.5 ms per value.
//
//  - wagner_phi_fourier: the Fourier sine integral of F(k) = Re C(k) (BAH ch. 5),
//      phi(s) = (2/pi) int_0^inf F(k)/k sin(ks) dk
//             = 1/2 + (2/pi) int_0^inf (F(k) - 1/2)/k sin(ks) dk,
//    whose integrand decays like 1/(16 k^3); adaptive Gauss-Kronrod on half-periods of sin(ks)
//    up to k = K = max(20, 60/s), and the tail from K to infinity by repeated integration by
//    parts of the asymptotic expansion of F (A&S 9.7.2). A cross-check: its cost grows like s
//    (20 ms at s = 100).
//
// R. T. Jones' approximation (NACA Report 681, 1940):
//    phi_J(s) = 1 - 0.165 e^{-0.0455 s} - 0.335 e^{-0.3 s}.
// All three return 0 for s < 0 (no lift before the start).

namespace wakesweep::model {

double wagner_phi(double s);         // exact, branch-cut integral [-]
double wagner_phi_fourier(double s); // exact, Fourier integral of Re C(k) [-]
double wagner_phi_jones(double s);   // R. T. Jones' two-exponential approximation [-]

} // namespace wakesweep::model
