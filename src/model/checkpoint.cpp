// Checkpoint and restart of a Simulation (checkpoint.hpp): the state saved where run() ends and
// put back where the next run() starts, and the rules of a restart with other parameters.
#include "wakesweep/model/checkpoint.hpp"

#include "wakesweep/model/simulation.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace wakesweep::model {

namespace {

std::string text(double v) {
    char buf[64];
    const auto res = std::to_chars(buf, buf + sizeof buf, v);
    return std::string(buf, res.ptr);
}

const char* text(bool v) {
    return v ? "true" : "false";
}

const char* text(MotionType v) {
    return v == MotionType::aeroelastic ? "aeroelastic" : "prescribed";
}

const char* text(WakeModel v) {
    return v == WakeModel::free ? "free" : "flat";
}

const char* text(SheddingScheme v) {
    return v == SheddingScheme::stage_kutta ? "stage_kutta" : "fixed_position";
}

} // namespace

std::string restart_conflict(const CaseSpec& previous, const Checkpoint& c, const CaseSpec& next) {
    std::string why;
    // The first key that differs, as "KEY changes from A to B (REASON)".
    const auto check = [&why](const char* key, const auto& a, const auto& b, const char* reason) {
        if (!why.empty() || a == b) return;
        why =
            std::string(key) + " changes from " + text(a) + " to " + text(b) + " (" + reason + ")";
    };
    const char* wake = "the wake in the checkpoint was shed and convected with the old one";
    check("section.chord", previous.section.chord, next.section.chord,
          "the wake and the plate's position are lengths of the old chord");
    check("motion.type", previous.motion.type, next.motion.type,
          "the checkpoint's state belongs to the old motion");
    const MotionSpec &pm = previous.motion, &nm = next.motion;
    if (pm.type == MotionType::aeroelastic) {
        const char* dof = "a degree of freedom would start or stop moving with its old rate";
        check("motion.free.x", pm.free.x, nm.free.x, dof);
        check("motion.free.z", pm.free.z, nm.free.z, dof);
        check("motion.free.alpha", pm.free.alpha, nm.free.alpha, dof);
    } else {
        const char* path = "a prescribed motion is a function of time: the plate would jump";
        check("motion.initial.Hx", pm.initial.Hx, nm.initial.Hx, path);
        check("motion.initial.Hz", pm.initial.Hz, nm.initial.Hz, path);
        check("motion.initial.alpha_deg", pm.initial.alpha_deg, nm.initial.alpha_deg, path);
        check("motion.pitch.amplitude_deg", pm.pitch.amplitude_deg, nm.pitch.amplitude_deg, path);
        check("motion.pitch.frequency_hz", pm.pitch.frequency_hz, nm.pitch.frequency_hz, path);
        check("motion.pitch.phase_deg", pm.pitch.phase_deg, nm.pitch.phase_deg, path);
        check("motion.plunge.amplitude", pm.plunge.amplitude, nm.plunge.amplitude, path);
        check("motion.plunge.frequency_hz", pm.plunge.frequency_hz, nm.plunge.frequency_hz, path);
        check("motion.plunge.phase_deg", pm.plunge.phase_deg, nm.plunge.phase_deg, path);
    }
    const SolverSpec &ps = previous.solver, &ns = next.solver;
    check("solver.dt", c.dt, ns.dt,
          "the step index is the time, t = step dt, and the wake's spacing is the step's");
    check("solver.wake", ps.wake, ns.wake, wake);
    check("solver.shedding", ps.shedding, ns.shedding, wake);
    check("solver.vortex_core", ps.vortex_core, ns.vortex_core, wake);
    check("solver.far_wake.distance", ps.far_wake.distance, ns.far_wake.distance, wake);
    check("solver.far_wake.spacing", ps.far_wake.spacing, ns.far_wake.spacing, wake);
    check("solver.far_wake.skip", static_cast<double>(ps.far_wake.skip),
          static_cast<double>(ns.far_wake.skip), wake);
    check("solver.far_wake.max_vortices", static_cast<double>(ps.far_wake.max_vortices),
          static_cast<double>(ns.far_wake.max_vortices), wake);
    if (!why.empty()) return why;
    if (std::llround(ns.t_end / ns.dt) <= c.step)
        return "solver.t_end = " + text(ns.t_end) + " s is not after the checkpoint's time " +
               text(c.time) + " s (a restart runs on to the new t_end)";
    return {};
}

void Simulation::restart_from(const Checkpoint& c) {
    if (c.x.size() != c.z.size() || c.x.size() != c.gamma.size())
        throw std::invalid_argument("checkpoint: x, z and gamma have different lengths");
    m_restart = c;
}

std::int64_t Simulation::resume(SectionState& s, StepLoads& before) {
    m_nascent_from = 0;
    if (!m_restart) return 0;
    const Checkpoint& c = *m_restart;
    if (m_steps <= c.step)
        throw std::invalid_argument("restart at step " + std::to_string(c.step) +
                                    ": solver.t_end is not after the checkpoint");
    // Sized once, before the time loop: the vortices there plus one per step to come.
    const std::size_t n = c.x.size();
    const std::size_t cap = n + static_cast<std::size_t>(m_steps - c.step) + 3;
    if (cap > m_x.size()) {
        for (auto* v : {&m_x, &m_z, &m_g, &m_x0, &m_z0, &m_xs, &m_zs, &m_ax, &m_az})
            v->assign(cap, 0.0);
        m_eval.reserve(cap);
        if (!m_input.flat_wake)
            m_eval.reserve_wake_sums(wake_sums_capacity(m_input.kernel.kind, cap));
    }
    std::copy(c.x.begin(), c.x.end(), m_x.begin());
    std::copy(c.z.begin(), c.z.end(), m_z.begin());
    std::copy(c.gamma.begin(), c.gamma.end(), m_g.begin());
    m_n_free = n;
    m_flow.Gamma_b0 = c.Gamma_b0;
    s = SectionState{};
    if (m_aeroelastic) {
        s.Hx = c.Hx, s.Hz = c.Hz, s.alpha = c.alpha;
        s.Hx_dot = c.Hx_dot, s.Hz_dot = c.Hz_dot, s.alpha_dot = c.alpha_dot;
    }
    before = StepLoads{};
    before.valid = c.loads_valid;
    if (c.loads_valid) {
        before.Fn = c.Fn, before.Ft = c.Ft, before.M = c.M;
        before.leading_edge_suction = c.leading_edge_suction;
    }
    // A nascent vortex released at the same circle point starts the step at zero exactly, as
    // in the run that never stopped; with another shed offset (a new u_inf moves it) the Kutta
    // condition sets it at the first step.
    const bool keep_zero =
        m_stage_kutta && c.step > 0 && c.nascent_gamma == 0.0 && c.shed_offset == m_delta;
    m_nascent_from = keep_zero ? c.step - 1 : c.step;
    return c.step;
}

void Simulation::save_checkpoint(std::int64_t step, const SectionState& s, const StepLoads& before,
                                 bool released) {
    Checkpoint& c = m_checkpoint;
    c.step = step;
    c.time = static_cast<double>(step) * m_dt; // as the time loop computes it
    c.dt = m_dt;
    c.shed_offset = m_delta;
    c.Gamma_b0 = m_flow.Gamma_b0;
    PlateKinematics k;
    if (m_aeroelastic) {
        k.H = cplx(s.Hx, s.Hz), k.H_dot = cplx(s.Hx_dot, s.Hz_dot);
        k.alpha = s.alpha, k.alpha_dot = s.alpha_dot;
    } else {
        k = prescribed(c.time);
    }
    c.Hx = k.H.real(), c.Hz = k.H.imag(), c.alpha = k.alpha;
    c.Hx_dot = k.H_dot.real(), c.Hz_dot = k.H_dot.imag(), c.alpha_dot = k.alpha_dot;
    const std::size_t n = released && m_n_free > 0 ? m_n_free - 1 : m_n_free;
    c.x.assign(m_x.begin(), m_x.begin() + static_cast<std::ptrdiff_t>(n));
    c.z.assign(m_z.begin(), m_z.begin() + static_cast<std::ptrdiff_t>(n));
    c.gamma.assign(m_g.begin(), m_g.begin() + static_cast<std::ptrdiff_t>(n));
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (m_stage_kutta) {
        const cplx xs = k.map(m_flow).to_physical(m_zeta_star);
        c.nascent_x = xs.real(), c.nascent_z = xs.imag();
        c.nascent_gamma = step > m_nascent_from ? 0.0 : nan;
    } else {
        c.nascent_x = c.nascent_z = c.nascent_gamma = nan;
    }
    c.loads_valid = before.valid;
    c.Fn = before.Fn, c.Ft = before.Ft, c.M = before.M;
    c.leading_edge_suction = before.leading_edge_suction;
}

} // namespace wakesweep::model
