#include "wakesweep/model/linear_reference.hpp"

#include "wakesweep/model/conformal_map.hpp"
#include "wakesweep/model/describing_function.hpp"
#include "wakesweep/model/flutter.hpp"
#include "wakesweep/model/linear_gust.hpp"

namespace wakesweep::model {

std::optional<LinearReference> linear_reference(const CaseSpec& spec) {
    if (spec.motion.type != MotionType::aeroelastic) return std::nullopt;
    const LinearResults p = linear_results(spec);
    const TypicalSection section = typical_section(spec);
    const FlutterPoint pk = flutter_pk(section);
    const double scale = section.b * section.omega_alpha; // U = V b omega_alpha
    const PredictedLco lco = predicted_lco(spec);
    LinearReference r;
    r.flutter_speed_p = p.flutter_speed;
    r.flutter_frequency_hz_p = p.flutter_frequency_hz;
    r.flutter_reduced_frequency_p = p.flutter_reduced_frequency;
    r.flutter_speed_pk = pk.speed * scale;
    r.flutter_frequency_hz_pk = pk.frequency * section.omega_alpha / (2.0 * k_pi);
    r.divergence_speed = p.divergence_speed;
    r.plunge_decay_rate = p.plunge_decay_rate;
    r.plunge_frequency_hz = p.plunge_frequency_hz;
    r.pitch_decay_rate = p.pitch_decay_rate;
    r.pitch_frequency_hz = p.pitch_frequency_hz;
    r.lco_amplitude_deg = lco.amplitude_deg;
    r.lco_frequency_hz = lco.frequency_hz;
    if (spec.gust.type != GustType::none && spec.flow.u_inf > 0.0) {
        const LinearGustResponse g = linear_gust_response(spec);
        r.has_gust = true;
        r.gust_peak_lift = g.peak_lift, r.gust_peak_lift_time = g.peak_lift_time;
        r.gust_peak_Hz = g.peak_Hz, r.gust_peak_Hz_time = g.peak_Hz_time;
        r.gust_peak_alpha = g.peak_alpha, r.gust_peak_alpha_time = g.peak_alpha_time;
    }
    return r;
}

} // namespace wakesweep::model
