#pragma once
// Far-wake model (solver.far_wake, docs/numerics.md): vortices more than `distance` chords
// behind the trailing edge are amalgamated, in the spirit of Spalart's merging (J. Comput.
// Phys. 1988; criterion growing with the distance from the body). A vortex beyond the
// distance and the nearest earlier vortex of its sign in shedding order, found over at most
// `skip` vortices of the opposite sign (skip 0: its neighbour only), also beyond the distance
// and closer than
//   s(xi) = spacing * (xi / distance)^2 chords     (xi: chords behind the trailing edge)
// become one with the sum of their circulations at their circulation-weighted centroid:
//   G = G_a + G_b,   z = (G_a z_a + G_b z_b) / G,
// a convex combination (same signs only), which conserves the circulation (Kelvin's theorem,
// to round-off) and its first moment (the linear impulse of the wake, the far field's
// leading terms). Since s grows like xi^2, a wake of one sign beyond the distance keeps about
// distance / spacing vortices however long it grows. With skip 0 an oscillating wake keeps in
// addition one vortex per sign change (two per cycle), so its count grows linearly; with
// skip > 0 the two rows of the vortex street merge within each row once s exceeds the
// wavelength, and the count is bounded (docs/numerics.md). The order of the vortices in
// storage is kept; with skip > 0 it need not be their order along the stream.
//
// With max_vortices = M > 0 the spacing law gives way to a budget: after every step, while
// more than M vortices lie beyond the distance, the candidate pair (a vortex beyond it and its
// candidate as above, also beyond it) whose merge changes the far field least is merged, the
// same centroid merge. The merge keeps the zeroth and first moments and changes the second,
// sum G (z - z0)^2, by G_a G_b / (G_a + G_b) (z_a - z_b)^2, whose velocity at the trailing
// edge falls like 1/r^3, so the pair of least
//   e = |G_a G_b / (G_a + G_b)| |z_a - z_b|^2 / r^3      (r: trailing edge to the centroid)
// goes first. The count beyond the distance then grows by one a step until it is M and stays
// there: the cost per step is constant once the wake is M steps past the distance
// (docs/numerics.md, "A vortex budget").

#include "wakesweep/model/case_spec.hpp"

#include <complex>
#include <cstddef>

namespace wakesweep::model {

// Amalgamates in place the n vortices (x, z, gamma; index 0 the oldest) beyond the far-wake
// distance behind the trailing edge te (physical plane) along the unit free-stream direction
// e; returns the new count (order kept). distance == 0: nothing changes.
std::size_t amalgamate_far_wake(double* x, double* z, double* gamma, std::size_t n,
                                std::complex<double> te, std::complex<double> e, double chord,
                                const FarWakeSpec& spec);

} // namespace wakesweep::model
