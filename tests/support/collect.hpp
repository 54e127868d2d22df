#pragma once
// Test helpers: an Observer that keeps every sample, and least-squares fits of histories.

#include "wakesweep/model/observer.hpp"
#include "wakesweep/model/simulation.hpp"

#include <Eigen/Dense>

#include <complex>
#include <vector>

namespace wakesweep::testing {

struct Collector final : model::Observer {
    std::vector<model::HistorySample> rows;
    std::vector<double> snapshot_times;
    std::vector<double> last_x, last_z, last_gamma;
    std::vector<double> gamma_sums; // sum of wake circulation of each snapshot
    void history(const model::HistorySample& s) override { rows.push_back(s); }
    void wake(const model::WakeSnapshot& w) override {
        snapshot_times.push_back(w.time);
        last_x.assign(w.x.begin(), w.x.end());
        last_z.assign(w.z.begin(), w.z.end());
        last_gamma.assign(w.gamma.begin(), w.gamma.end());
        double s = 0;
        for (double g : w.gamma) s += g;
        gamma_sums.push_back(s);
    }
};

inline Collector run(const model::CaseSpec& spec, model::CaseOutcome* outcome = nullptr) {
    Collector c;
    model::Simulation sim(spec);
    const model::CaseOutcome o = sim.run(c);
    if (outcome != nullptr) *outcome = o;
    return c;
}

// Complex amplitude Y of y(t) ~ c + Re(Y e^{i w t}) by least squares.
inline std::complex<double> harmonic_fit(const std::vector<double>& t, const std::vector<double>& y,
                                         double w) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(t.size()), 3);
    Eigen::VectorXd b(static_cast<Eigen::Index>(t.size()));
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
        const double ti = t[static_cast<std::size_t>(i)];
        A(i, 0) = 1.0, A(i, 1) = std::cos(w * ti), A(i, 2) = std::sin(w * ti);
        b(i) = y[static_cast<std::size_t>(i)];
    }
    const Eigen::Vector3d x = A.colPivHouseholderQr().solve(b);
    return {x(1), -x(2)};
}

// Steady value c0 of y(t) ~ c0 + c1 / t + c2 / t^2 (the algebraic tail of Wagner's function).
inline double tail_fit(const std::vector<double>& t, const std::vector<double>& y) {
    Eigen::MatrixXd A(static_cast<Eigen::Index>(t.size()), 3);
    Eigen::VectorXd b(static_cast<Eigen::Index>(t.size()));
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
        const double ti = t[static_cast<std::size_t>(i)];
        A(i, 0) = 1.0, A(i, 1) = 1.0 / ti, A(i, 2) = 1.0 / (ti * ti);
        b(i) = y[static_cast<std::size_t>(i)];
    }
    return A.colPivHouseholderQr().solve(b)(0);
}

} // namespace wakesweep::testing
