#pragma once
// The linear-theory reference of one case, computed once (linear_reference) and read by name by
// everyone who needs it: the case file's `linear.<name>` root attributes (io/run_case.hpp), the
// study metrics `linear_<name>` (study/metrics.hpp) and the flutter search's table
// (study/flutter_search.hpp). Each name says its method where there is more than one: `_p` is
// the exact p method (flutter.hpp: the poles a time-domain run shows), `_pk` the p-k method;
// both give the same flutter speed up to their tolerances, not the same bits.
//
// Adding a quantity (e.g. a gust response reference): a field below, its line in
// visit_linear_reference, its computation in linear_reference(); every `linear.*` attribute
// follows from the visitor.

#include "wakesweep/model/case_spec.hpp"

#include <limits>
#include <optional>

namespace wakesweep::model {

struct LinearReference {
    static constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    double flutter_speed_p = nan;             // exact p method, Theodorsen's C [m/s]
    double flutter_frequency_hz_p = nan;      // its frequency [Hz]
    double flutter_reduced_frequency_p = nan; // k_F = omega_F l / (2 U_F) [-]
    double flutter_speed_pk = nan;            // p-k method [m/s]
    double flutter_frequency_hz_pk = nan;     // its frequency [Hz]
    double divergence_speed = nan;            // static divergence (lambda = 0, C = 1) [m/s]
    double plunge_decay_rate = nan;   // p method at the case's flow.u_inf, plunge mode [1/s]
    double plunge_frequency_hz = nan; // its damped frequency [Hz]
    double pitch_decay_rate = nan;    // p method at the case's flow.u_inf, pitch mode [1/s]
    double pitch_frequency_hz = nan;  // its damped frequency [Hz]
    double lco_amplitude_deg = nan;   // describing function: stable LCO at flow.u_inf [deg]
    double lco_frequency_hz = nan;    // its frequency [Hz]
    // Gust cases only (gust.type not none; linear_gust.hpp, Duhamel integrals of Wagner's and
    // Kussner's functions): the linear response's peaks. Visited only when has_gust, so cases
    // without a gust keep exactly their attributes.
    bool has_gust = false;
    double gust_peak_lift = nan;       // max |L| [N/m]
    double gust_peak_lift_time = nan;  // its time [s]
    double gust_peak_Hz = nan;         // max |Hz - Hz_e| [m]
    double gust_peak_Hz_time = nan;    // its time [s]
    double gust_peak_alpha = nan;      // max |alpha - alpha_e| [rad]
    double gust_peak_alpha_time = nan; // its time [s]
};

// Calls v(name, units, value) for every quantity of `r` (LinearReference or const
// LinearReference), in storage order; `name` is the field's name.
template <class R, class V>
void visit_linear_reference(R& r, V&& v) {
    v("flutter_speed_p", "m/s", r.flutter_speed_p);
    v("flutter_frequency_hz_p", "Hz", r.flutter_frequency_hz_p);
    v("flutter_reduced_frequency_p", "1", r.flutter_reduced_frequency_p);
    v("flutter_speed_pk", "m/s", r.flutter_speed_pk);
    v("flutter_frequency_hz_pk", "Hz", r.flutter_frequency_hz_pk);
    v("divergence_speed", "m/s", r.divergence_speed);
    v("plunge_decay_rate", "1/s", r.plunge_decay_rate);
    v("plunge_frequency_hz", "Hz", r.plunge_frequency_hz);
    v("pitch_decay_rate", "1/s", r.pitch_decay_rate);
    v("pitch_frequency_hz", "Hz", r.pitch_frequency_hz);
    v("lco_amplitude_deg", "deg", r.lco_amplitude_deg);
    v("lco_frequency_hz", "Hz", r.lco_frequency_hz);
    if (r.has_gust) {
        v("gust_peak_lift", "N/m", r.gust_peak_lift);
        v("gust_peak_lift_time", "s", r.gust_peak_lift_time);
        v("gust_peak_Hz", "m", r.gust_peak_Hz);
        v("gust_peak_Hz_time", "s", r.gust_peak_Hz_time);
        v("gust_peak_alpha", "rad", r.gust_peak_alpha);
        v("gust_peak_alpha_time", "s", r.gust_peak_alpha_time);
    }
}

// The reference of an aeroelastic case (flutter.hpp: linear_results, flutter_pk,
// describing_function.hpp: predicted_lco; NaN where a quantity does not exist); nullopt for a
// prescribed motion, which has no springs. Throws std::exception when the section has no
// typical-section equivalent. About 1 ms for linear springs.
std::optional<LinearReference> linear_reference(const CaseSpec& spec);

} // namespace wakesweep::model
