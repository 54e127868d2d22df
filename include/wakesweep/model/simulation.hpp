#pragma once
// One case: plate motion (prescribed, or the typical section of paper Sec. IV on springs),
// trailing-edge shedding, free or flat wake, fourth-order Runge-Kutta of wake and structure
// together with the loads evaluated at every stage. See docs/numerics.md for the shedding
// schemes and docs/model.md for the equations.

#include "wakesweep/model/aerodynamics.hpp"
#include "wakesweep/model/case_spec.hpp"
#include "wakesweep/model/checkpoint.hpp"
#include "wakesweep/model/gust.hpp"
#include "wakesweep/model/observer.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <vector>

namespace wakesweep::model {

// Structural state of the section (aeroelastic cases).
struct SectionState {
    double Hx = 0, Hz = 0, alpha = 0;             // [m], [m], [rad]
    double Hx_dot = 0, Hz_dot = 0, alpha_dot = 0; // [m/s], [m/s], [rad/s]
};

// The loads and rates one Runge-Kutta stage sees.
struct StageResult {
    PlateKinematics kin;    // accelerations included
    Loads loads;            // Fn, Ft, M (counter-clockwise), suctions
    double Gamma_b = 0;     // [m^2/s]
    double Gamma_n = 0;     // nascent strength (stage_kutta) [m^2/s]
    double Gamma_n_dot = 0; // its rate [m^2/s^2]
};

class Simulation {
  public:
    explicit Simulation(const CaseSpec& spec);

    // Runs to t_end, reporting to the observer. `stop` is polled every step (SIGTERM).
    CaseOutcome run(Observer& observer, const std::atomic<bool>* stop = nullptr);

    double shed_offset() const { return m_delta; } // delta of zeta* = R (1 + delta)
    std::int64_t steps() const { return m_steps; } // number of time steps
    const FlowParams& flow() const { return m_flow; }
    // Mass and inertia per unit span from sigma and mu (Eq. 29) [kg/m], [kg m].
    double mass() const { return m_mass; }
    double inertia() const { return m_inertia; }

    // Checkpoint and restart (checkpoint.hpp, src/model/checkpoint.cpp). restart_from: the next
    // run() starts from `c` (its step, state and wake) instead of motion.initial; the caller
    // checks restart_conflict() first. checkpoint(): the state where the last run() ended
    // (step 0 before any run).
    void restart_from(const Checkpoint& c);
    const Checkpoint& checkpoint() const { return m_checkpoint; }

  private:
    PlateKinematics prescribed(double t) const; // motion.type prescribed
    // Kinematics of the plate in state (t, s): the section's state, or the prescribed motion
    // (accelerations zero for the section; solve_accelerations sets them).
    PlateKinematics kinematics(double t, const SectionState& s) const;
    // Strength of the nascent vortex from the Kutta condition (Eq. 20, Kelvin-consistent):
    //   Gamma* = -(pi l U_e + Gamma_b0 + W + G) / kappa*,  W = sum_j Gamma_j kappa(zeta_j),
    //   G the gust's wash on the plate (gust.hpp; absent without a gust).
    double kutta_strength(const PlateKinematics& k, double W, const GustPlateTerms& g) const;
    StageResult evaluate(double t, const SectionState& s, double* x, double* z, bool nascent_zero);
    // The loads of a stage for given accelerations (affine in dV_n/dt and alpha_ddot), with
    // the nascent vortex's rate of growth; gamma_dot receives that rate.
    struct StageContext;
    Loads stage_loads(const StageContext& c, const PlateKinematics& k, double& gamma_dot) const;
    // Solves the equations of motion (Eqs. 30-32 in implicit form) of the free degrees of
    // freedom for the accelerations; writes them into kin.
    void solve_accelerations(const StageContext& c, const SectionState& s,
                             PlateKinematics& kin) const;
    // Runge-Kutta-weighted mean of the stage loads over one step.
    struct StepLoads {
        double Fn = 0, Ft = 0, M = 0, leading_edge_suction = 0;
        bool valid = false;
    };
    // One classical fourth-order Runge-Kutta step of wake and structure together from
    // (t, s), whose first stage r1 is evaluated already; advances m_x, m_z and s, returns the
    // step's weighted loads.
    StepLoads rk4_step(double t, SectionState& s, const StageResult& r1);
    // Releases a vortex at zeta* with the strength the Kutta condition gives in (t, s).
    void shed(double t, const SectionState& s);
    // The sample at the state of time t: kinematics and circulation of that state; loads the
    // mean of the Runge-Kutta-weighted loads of the steps before and after t (one of them at
    // the ends of the run), see docs/numerics.md.
    HistorySample sample(double t, const StageResult& r, const StepLoads& before,
                         const StepLoads& after) const;
    std::size_t n_all() const { return m_n_free + (m_stage_kutta ? 1 : 0); }
    // The state the case starts from (motion.initial; rates of held degrees of freedom zero).
    SectionState initial_state() const;
    // How the case ends at the stage r1 of time t, if it does: loads or state not finite
    // (diverged for an aeroelastic case, else failed), or beyond solver.divergence.
    std::optional<CaseOutcome> stage_failure(double t, const SectionState& s,
                                             const StageResult& r1) const;
    // Amalgamates the far wake (far_wake.hpp) behind the trailing edge of the state (t, s).
    void amalgamate_far_wake_at(double t, const SectionState& s);
    // The first step of run(): 0, or the restart's step with its state, wake and loads put in
    // place (checkpoint.cpp).
    std::int64_t resume(SectionState& s, StepLoads& before);
    // Records the state at the start of `step` (released: the fixed-position scheme has already
    // released this step's vortex, which the checkpoint leaves out).
    void save_checkpoint(std::int64_t step, const SectionState& s, const StepLoads& before,
                         bool released);

    CaseSpec m_spec;
    FlowParams m_flow;
    ConformalMap m_map0;
    bool m_aeroelastic = false, m_stage_kutta = true;
    double m_dt = 0, m_delta = 0;
    std::int64_t m_steps = 0;
    cplx m_zeta_star;
    double m_kappa_star = 0; // kappa(zeta*) of the Kutta condition
    GustField m_gust;        // frozen gust field (inactive for gust.type none)
    // Section parameters (SI, radians).
    double m_mass = 0, m_inertia = 0, m_wx = 0, m_wz = 0, m_wa = 0;
    double m_cx = 0, m_cz = 0, m_ca = 0; // viscous damping coefficients
    double m_Hx_e = 0, m_Hz_e = 0, m_alpha_e = 0;

    // Wake, structure of arrays; the last slot holds the nascent vortex (stage_kutta).
    std::size_t m_n_free = 0;
    std::vector<double> m_x, m_z, m_g;
    std::vector<double> m_x0, m_z0, m_xs, m_zs, m_ax, m_az; // Runge-Kutta buffers
    WakeEvaluator m_eval;
    WakeEvaluator::Input m_input{};

    std::optional<Checkpoint> m_restart; // where the next run() starts
    Checkpoint m_checkpoint;             // where the last run() ended
    std::int64_t m_nascent_from = 0;     // steps after this one start with a zero nascent vortex
};

} // namespace wakesweep::model
