// Signal analysis (study/signal_analysis.hpp): damped-sinusoid fit (checked against the
// envelope-decay oracle of tests/support/envelope_oracle.hpp), the significant bandwidth,
// steady values. Every reference is a synthetic signal with a known answer;
// each test states its tolerance. Noise is white Gaussian from std::mt19937_64 through
// Box-Muller (both fully specified, so the samples are the same on every platform) at a given
// SNR = 10 log10(mean square of the clean signal about its mean / noise variance).
// Tolerances with noise are set above the largest error seen over seeds 1..100 (quoted), so
// they hold for the fixed seed with margin and still catch a broken estimator.

#include "support/envelope_oracle.hpp"
#include "wakesweep/study/signal_analysis.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <numbers>
#include <random>
#include <vector>

using namespace wakesweep::study;

namespace {

constexpr double k_pi = std::numbers::pi;

struct Mode {
    double f;     // [Hz]
    double sigma; // [1/s], > 0 decays
    double a;     // amplitude at t = t0
    double phi;   // phase at t = t0 [rad]
};

// Adds white Gaussian noise of standard deviation sd (Box-Muller on std::mt19937_64).
void add_white_noise(std::vector<double>& y, double sd, std::uint64_t seed) {
    std::mt19937_64 gen(seed);
    auto uniform = [&gen] { return (static_cast<double>(gen() >> 11) + 1.0) * 0x1.0p-53; }; // (0,1]
    for (std::size_t i = 0; i < y.size(); i += 2) {
        const double r = std::sqrt(-2.0 * std::log(uniform()));
        const double th = 2.0 * k_pi * uniform();
        y[i] += sd * r * std::cos(th);
        if (i + 1 < y.size()) y[i + 1] += sd * r * std::sin(th);
    }
}

// c + sum a e^{-sigma tau} cos(2 pi f tau + phi) at tau = i dt (i < n), plus noise at snr_db.
std::vector<double> synth(double dt, std::size_t n, double c, const std::vector<Mode>& modes,
                          double snr_db = k_signal_inf, std::uint64_t seed = 1) {
    std::vector<double> y(n, c);
    for (std::size_t i = 0; i < n; ++i) {
        const double tau = dt * static_cast<double>(i);
        for (const Mode& m : modes)
            y[i] += m.a * std::exp(-m.sigma * tau) * std::cos(2.0 * k_pi * m.f * tau + m.phi);
    }
    if (std::isfinite(snr_db)) {
        double mean = 0.0, power = 0.0;
        for (double v : y) mean += v;
        mean /= static_cast<double>(n);
        for (double v : y) power += (v - mean) * (v - mean);
        power /= static_cast<double>(n);
        add_white_noise(y, std::sqrt(power / std::pow(10.0, snr_db / 10.0)), seed);
    }
    return y;
}

// The fitted mode nearest to frequency f (nullopt if none within 0.1 Hz).
std::optional<DampedMode> near(const ModeFit& fit, double f) {
    ModeBand band;
    band.f_min_hz = f - 0.1;
    band.f_max_hz = f + 0.1;
    return dominant_mode(fit, band);
}

double wrap(double phase) {
    return std::remainder(phase, 2.0 * k_pi);
}

constexpr double k_dt = 1e-3;      // [s]
constexpr std::size_t k_n = 20000; // 20 s: the record length of a typical aeroelastic case

} // namespace

TEST_CASE("one damped mode with an offset, no noise", "[signal]") {
    // Exact data: the pencil is exact up to round-off in the Gram matrix (its small singular
    // values sit near sqrt(eps) of the largest); tolerances 1e-7 relative on f, sigma, A and
    // 1e-7 on phase and offset are ~100x the errors seen (1e-9 .. 1e-8).
    const std::vector<double> y = synth(k_dt, k_n, 0.5, {{2.3, 0.4, 1.0, 0.3}});
    const ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
    REQUIRE(fit.status == FitStatus::ok);
    REQUIRE(fit.modes.size() == 1);
    const DampedMode& m = fit.modes[0];
    CHECK(m.oscillatory());
    CHECK(m.frequency_hz == Approx(2.3).epsilon(1e-7));
    CHECK(m.decay_rate == Approx(0.4).epsilon(1e-7));
    CHECK(m.damping_ratio == Approx(0.4 / std::hypot(0.4, 2.0 * k_pi * 2.3)).epsilon(1e-7));
    CHECK(m.amplitude == Approx(1.0).epsilon(1e-7));
    CHECK(std::abs(m.phase - 0.3) < 1e-7);
    CHECK(std::abs(fit.offset - 0.5) < 1e-7);
    CHECK(fit.residual_rms < 1e-9);
    CHECK(fit.t_ref == 0.0);
    CHECK(fit.samples == k_n);
    CHECK(fit.decimation > 1); // a 20 000-sample record is decimated
    CHECK(fit.order == 2);     // one conjugate pair; the offset is not a pole
    // Mean square over T = 19.999 s: A^2/2 (1 - e^{-2 sigma T}) / (2 sigma T).
    const double t = k_dt * static_cast<double>(k_n - 1);
    CHECK(m.mean_square == Approx(0.5 * (1.0 - std::exp(-0.8 * t)) / (0.8 * t)).epsilon(1e-6));
}

TEST_CASE("two modes, one growing, with offset and noise at 40 dB and 20 dB", "[signal]") {
    // 2.3 Hz growing (sigma = -0.1) and 5.1 Hz decaying (sigma = 0.3). Largest errors over seeds
    // 1..100: 40 dB: f 3.3e-5, sigma 0.32 % (5.1 Hz) / 0.07 % (2.3 Hz), A 0.24 %, offset
    // 2.9e-4; 20 dB: f 3.5e-4, sigma 3.5 % / 0.7 %, A 2.5 %, offset 2.9e-3, residual rms within
    // 2 % of the noise. Tolerances: f 0.02 % / 0.1 % (required: 0.5 %), sigma 1 % / 5 % ("a few
    // %"), A 1 % / 5 %, offset 1e-3 / 1e-2, residual 5 %.
    const std::vector<Mode> truth = {{2.3, -0.1, 0.6, 0.3}, {5.1, 0.3, 1.0, -1.0}};
    struct Level {
        double snr_db, tol_f, tol_sigma, tol_a, tol_offset;
    };
    for (const Level& level :
         {Level{40.0, 2e-4, 0.01, 0.01, 1e-3}, Level{20.0, 1e-3, 0.05, 0.05, 1e-2}}) {
        INFO("SNR " << level.snr_db << " dB");
        const std::vector<double> y = synth(k_dt, k_n, 0.5, truth, level.snr_db, 7);
        const ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
        REQUIRE(fit.status == FitStatus::ok);
        CHECK(std::abs(fit.offset - 0.5) < level.tol_offset);
        for (const Mode& t : truth) {
            INFO("mode " << t.f << " Hz");
            const std::optional<DampedMode> m = near(fit, t.f);
            REQUIRE(m);
            CHECK(m->frequency_hz == Approx(t.f).epsilon(level.tol_f));
            CHECK(std::abs(m->decay_rate - t.sigma) < level.tol_sigma * std::abs(t.sigma));
            CHECK(m->amplitude == Approx(t.a).epsilon(level.tol_a));
        }
        // The residual is the noise: rms within 5 % of its standard deviation.
        const double noise_sd = fit.signal_rms / std::pow(10.0, level.snr_db / 20.0);
        CHECK(fit.residual_rms == Approx(noise_sd).epsilon(0.05));
    }
}

TEST_CASE("close frequencies 2.3 and 2.5 Hz are resolved", "[signal]") {
    // 0.2 Hz apart = 4 Fourier bins of the 20 s record. Largest errors over seeds 1..100 at
    // 20 dB: f 9.3e-5, sigma 0.74 %, A 0.47 %, phase 5.3e-3 rad. Tolerances: noise-free 1e-6
    // (errors ~1e-9); 20 dB: f 0.05 %, sigma 3 %, A 3 %, phase 0.03 rad.
    const std::vector<Mode> truth = {{2.3, 0.2, 1.0, 0.3}, {2.5, 0.2, 0.7, 1.3}};
    for (double snr : {k_signal_inf, 20.0}) {
        INFO("SNR " << snr << " dB");
        const bool clean = !std::isfinite(snr);
        const std::vector<double> y = synth(k_dt, k_n, 0.0, truth, snr, 3);
        const ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
        REQUIRE(fit.status == FitStatus::ok);
        for (const Mode& t : truth) {
            const std::optional<DampedMode> m = near(fit, t.f);
            REQUIRE(m);
            CHECK(m->frequency_hz == Approx(t.f).epsilon(clean ? 1e-6 : 5e-4));
            CHECK(m->decay_rate == Approx(t.sigma).epsilon(clean ? 1e-6 : 0.03));
            CHECK(m->amplitude == Approx(t.a).epsilon(clean ? 1e-6 : 0.03));
            CHECK(std::abs(wrap(m->phase - t.phi)) < (clean ? 1e-6 : 0.03));
        }
    }
}

TEST_CASE("an undamped mode has a decay rate of zero within 1e-3 1/s", "[signal]") {
    // Largest |sigma| over seeds 1..100: 4.0e-5 (40 dB), 4.1e-4 (20 dB) 1/s; tolerances 2e-4
    // and 1e-3 1/s (required), noise-free 1e-8 1/s; the damping ratio within tolerance / omega.
    for (double snr : {k_signal_inf, 40.0, 20.0}) {
        INFO("SNR " << snr << " dB");
        const std::vector<double> y = synth(k_dt, k_n, 0.0, {{2.3, 0.0, 1.0, 0.3}}, snr, 11);
        const ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
        const std::optional<DampedMode> m = dominant_mode(fit);
        REQUIRE(m);
        CHECK(m->frequency_hz == Approx(2.3).epsilon(1e-4));
        const double tol = !std::isfinite(snr) ? 1e-8 : (snr > 30.0 ? 2e-4 : 1e-3);
        CHECK(std::abs(m->decay_rate) < tol);
        CHECK(std::abs(m->damping_ratio) < tol / (2.0 * k_pi * 2.3));
    }
}

TEST_CASE("dominant and least-damped modes", "[signal]") {
    // Exact data: 5.1 Hz has the larger amplitude at t_ref, the growing 2.3 Hz mode the larger
    // mean square; the least-damped one is the growing mode. Bands select either.
    const std::vector<double> y =
        synth(k_dt, k_n, 0.0, {{2.3, -0.1, 0.6, 0.3}, {5.1, 0.3, 1.0, -1.0}});
    const ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
    REQUIRE(fit.status == FitStatus::ok);
    REQUIRE(fit.modes.size() == 2);
    CHECK(fit.modes[0].frequency_hz == Approx(5.1)); // sorted by amplitude (default)
    CHECK(dominant_mode(fit)->frequency_hz == Approx(5.1));
    ModeBand by_energy;
    by_energy.by = ModeOrder::mean_square;
    CHECK(dominant_mode(fit, by_energy)->frequency_hz == Approx(2.3));
    CHECK(least_damped_mode(fit)->frequency_hz == Approx(2.3));
    ModeBand high;
    high.f_min_hz = 4.0;
    CHECK(dominant_mode(fit, high)->frequency_hz == Approx(5.1));
    CHECK(least_damped_mode(fit, high)->frequency_hz == Approx(5.1));
    ModeBand empty;
    empty.f_min_hz = 10.0;
    CHECK_FALSE(dominant_mode(fit, empty));
    CHECK_FALSE(least_damped_mode(fit, empty));
    // Sorting by mean square puts the growing mode first.
    ModeFitOptions options;
    options.sort_by = ModeOrder::mean_square;
    const ModeFit by_ms = fit_damped_modes(UniformSignal{0.0, k_dt, y}, options);
    REQUIRE(by_ms.status == FitStatus::ok);
    CHECK(by_ms.modes[0].frequency_hz == Approx(2.3));
}

TEST_CASE("analysis window, time origin and options", "[signal]") {
    // Window [5, 15] s of a record starting at t0 = 2 s: amplitude and phase refer to t_ref = 5
    // (A e^{-sigma 3}, phi + 2 pi f 3). Exact data; tolerance 1e-7.
    const double t0 = 2.0;
    const std::vector<double> y = synth(k_dt, k_n, 0.1, {{3.0, 0.4, 1.0, 0.3}});
    ModeFitOptions options;
    options.t_start = 5.0;
    options.t_end = 15.0;
    const ModeFit fit = fit_damped_modes(UniformSignal{t0, k_dt, y}, options);
    REQUIRE(fit.status == FitStatus::ok);
    CHECK(fit.t_ref == Approx(5.0).margin(1e-12));
    CHECK(fit.t_last == Approx(15.0).margin(1e-12));
    CHECK(fit.samples == 10001);
    const DampedMode& m = fit.modes[0];
    CHECK(m.amplitude == Approx(std::exp(-0.4 * 3.0)).epsilon(1e-7));
    CHECK(std::abs(wrap(m.phase - (0.3 + 2.0 * k_pi * 3.0 * 3.0))) < 1e-7);
    CHECK(std::abs(fit.offset - 0.1) < 1e-7);

    // A fixed decimation factor, a given bandwidth and no decimation give the same mode
    // (tolerance 1e-6 relative).
    for (int variant = 0; variant < 3; ++variant) {
        ModeFitOptions o;
        if (variant == 0) o.decimation = 10;
        if (variant == 1) o.max_frequency_hz = 5.0;
        if (variant == 2) o.decimation = 1;
        const std::vector<double> short_y(y.begin(), y.begin() + 4000);
        const ModeFit f = fit_damped_modes(UniformSignal{t0, k_dt, short_y}, o);
        INFO("variant " << variant << " q = " << f.decimation);
        REQUIRE(f.status == FitStatus::ok);
        if (variant == 0) CHECK(f.decimation == 10);
        // 8 samples per period at 5 Hz would be q = 25, but at least 256 samples stay: 4000/256.
        if (variant == 1) CHECK(f.decimation == 15);
        if (variant == 2) CHECK(f.decimation == 1);
        CHECK(f.modes[0].frequency_hz == Approx(3.0).epsilon(1e-6));
        CHECK(f.modes[0].decay_rate == Approx(0.4).epsilon(1e-6));
    }

    // fixed_order = 2 gives one pair; max_order = 1 cannot hold a pair (no oscillation).
    ModeFitOptions fixed;
    fixed.fixed_order = 2;
    CHECK(fit_damped_modes(UniformSignal{t0, k_dt, y}, fixed).modes.size() == 1);
    ModeFitOptions one;
    one.max_order = 1;
    CHECK_FALSE(dominant_mode(fit_damped_modes(UniformSignal{t0, k_dt, y}, one)));
}

TEST_CASE("heavily oversampled and short records", "[signal]") {
    // 0.6 and 3 periods at 5e4 samples per period; exact data, tolerance 1e-6 relative.
    for (double dt : {1e-5, 5e-5}) {
        INFO("dt = " << dt);
        const std::vector<double> y = synth(dt, k_n, 0.1, {{3.0, 0.4, 1.0, 0.3}});
        const ModeFit fit = fit_damped_modes(UniformSignal{0.0, dt, y});
        const std::optional<DampedMode> m = dominant_mode(fit);
        REQUIRE(m);
        CHECK(m->frequency_hz == Approx(3.0).epsilon(1e-6));
        CHECK(m->decay_rate == Approx(0.4).epsilon(1e-6));
        CHECK(m->amplitude == Approx(1.0).epsilon(1e-6));
    }
}

TEST_CASE("aperiodic terms: divergence and a slow tail", "[signal]") {
    // A real growing exponential (static divergence) is an aperiodic mode with frequency 0 and
    // damping ratio -1, left out of dominant_mode unless asked. Exact data, tolerance 1e-6.
    std::vector<double> y(k_n);
    for (std::size_t i = 0; i < k_n; ++i) {
        const double t = k_dt * static_cast<double>(i);
        y[i] = 0.01 * std::exp(0.3 * t) + 0.1 * std::exp(-0.2 * t) * std::cos(2.0 * k_pi * 3.0 * t);
    }
    const ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
    REQUIRE(fit.status == FitStatus::ok);
    CHECK(dominant_mode(fit)->frequency_hz == Approx(3.0).epsilon(1e-6));
    ModeBand all;
    all.include_aperiodic = true;
    all.by = ModeOrder::mean_square;
    const std::optional<DampedMode> d = dominant_mode(fit, all);
    REQUIRE(d);
    CHECK_FALSE(d->oscillatory());
    CHECK(d->decay_rate == Approx(-0.3).epsilon(1e-6));
    CHECK(d->damping_ratio == -1.0);
    CHECK(d->amplitude == Approx(0.01).epsilon(1e-6));
    CHECK(d->phase == 0.0);
}

TEST_CASE("non-uniform times are resampled", "[signal]") {
    // Steps varying by +-30 %: cubic resampling error ~(2 pi f h)^4 / 100 ~ 1e-8, so the fit
    // matches to 1e-6 relative.
    std::vector<double> t(5000), y(5000);
    double time = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) {
        t[i] = time;
        y[i] = 0.2 + std::exp(-0.4 * time) * std::cos(2.0 * k_pi * 2.3 * time + 0.3);
        time += 2e-3 * (1.0 + 0.3 * std::sin(0.37 * static_cast<double>(i)));
    }
    const ModeFit fit = fit_damped_modes(t, y);
    REQUIRE(fit.status == FitStatus::ok);
    CHECK(fit.modes[0].frequency_hz == Approx(2.3).epsilon(1e-6));
    CHECK(fit.modes[0].decay_rate == Approx(0.4).epsilon(1e-6));
    CHECK(std::abs(fit.offset - 0.2) < 1e-6);

    const ResampledSignal r = resample_uniform(t, y);
    REQUIRE(r.status == FitStatus::ok);
    CHECK(r.t0 == 0.0);
    CHECK(r.dt == Approx((t.back() - t.front()) / 4999.0));
    double worst = 0.0;
    for (std::size_t i = 0; i < r.values.size(); ++i) {
        const double ti = r.t0 + r.dt * static_cast<double>(i);
        const double exact = 0.2 + std::exp(-0.4 * ti) * std::cos(2.0 * k_pi * 2.3 * ti + 0.3);
        worst = std::max(worst, std::abs(r.values[i] - exact));
    }
    CHECK(worst < 1e-7);
    // Uniform times are copied as they are; bad times are rejected.
    const std::vector<double> tu = {0.0, 0.5, 1.0, 1.5}, yu = {1.0, 2.0, 3.0, 5.0};
    const ResampledSignal u = resample_uniform(tu, yu);
    CHECK(u.status == FitStatus::ok);
    CHECK(u.values == yu);
    CHECK(u.dt == 0.5);
    const std::vector<double> back = {0.0, 0.5, 0.4, 1.5};
    CHECK(resample_uniform(back, yu).status == FitStatus::invalid_argument);
    CHECK(resample_uniform(tu, std::vector<double>{1.0}).status == FitStatus::invalid_argument);
    CHECK(resample_uniform(std::vector<double>{0.0}, std::vector<double>{1.0}).status ==
          FitStatus::too_few_samples);
    CHECK(fit_damped_modes(back, yu).status == FitStatus::invalid_argument);
}

TEST_CASE("degenerate inputs give a status, never garbage or a throw", "[signal]") {
    // Documented results: constant -> constant_signal (offset = the value, no modes); fewer than
    // k_min_fit_samples -> too_few_samples; NaN/inf -> non_finite, or with the truncate policy a
    // fit of the samples before it; bad dt -> invalid_argument; white noise -> no_mode;
    // dominant_mode is nullopt for all of them.
    const std::vector<double> constant(1000, 3.0);
    ModeFit fit = fit_damped_modes(UniformSignal{0.0, k_dt, constant});
    CHECK(fit.status == FitStatus::constant_signal);
    CHECK(fit.offset == 3.0);
    CHECK(fit.modes.empty());
    CHECK_FALSE(dominant_mode(fit));

    const std::vector<double> few = {1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0, 2.0, 0.0, 1.0};
    fit = fit_damped_modes(UniformSignal{0.0, k_dt, few});
    CHECK(fit.status == FitStatus::too_few_samples);
    CHECK(fit.modes.empty());
    CHECK(fit_damped_modes(UniformSignal{0.0, k_dt, {}}).status == FitStatus::too_few_samples);

    std::vector<double> y = synth(k_dt, k_n, 0.0, {{1.6, 0.1, 1.0, 0.0}});
    y[5000] = std::numeric_limits<double>::quiet_NaN();
    fit = fit_damped_modes(UniformSignal{0.0, k_dt, y});
    CHECK(fit.status == FitStatus::non_finite);
    CHECK(fit.modes.empty());
    CHECK_FALSE(dominant_mode(fit));
    ModeFitOptions truncate;
    truncate.non_finite = NonFinitePolicy::truncate;
    fit = fit_damped_modes(UniformSignal{0.0, k_dt, y}, truncate);
    REQUIRE(fit.status == FitStatus::ok);
    CHECK(fit.samples == 5000);
    CHECK(fit.modes[0].frequency_hz == Approx(1.6).epsilon(1e-6));
    y[0] = std::numeric_limits<double>::infinity();
    CHECK(fit_damped_modes(UniformSignal{0.0, k_dt, y}).status == FitStatus::non_finite);
    CHECK(fit_damped_modes(UniformSignal{0.0, k_dt, y}, truncate).status ==
          FitStatus::too_few_samples);

    CHECK(fit_damped_modes(UniformSignal{0.0, 0.0, constant}).status ==
          FitStatus::invalid_argument);
    CHECK(fit_damped_modes(UniformSignal{0.0, -k_dt, constant}).status ==
          FitStatus::invalid_argument);
    CHECK(fit_damped_modes(UniformSignal{std::nan(""), k_dt, constant}).status ==
          FitStatus::invalid_argument);

    // A window outside the record, or reversed.
    ModeFitOptions outside;
    outside.t_start = 100.0;
    CHECK(fit_damped_modes(UniformSignal{0.0, k_dt, constant}, outside).status ==
          FitStatus::too_few_samples);
    ModeFitOptions reversed;
    reversed.t_start = 0.5;
    reversed.t_end = 0.1;
    CHECK(fit_damped_modes(UniformSignal{0.0, k_dt, constant}, reversed).status ==
          FitStatus::too_few_samples);

    // White noise: nothing stands above the plateau (seeds 1..100 all give no_mode).
    const std::vector<double> zero(k_n, 0.0);
    std::vector<double> pure(zero);
    add_white_noise(pure, 1.0, 5);
    fit = fit_damped_modes(UniformSignal{0.0, k_dt, pure});
    CHECK(fit.status == FitStatus::no_mode);
    CHECK(fit.modes.empty());
    CHECK(std::abs(fit.offset) < 0.04); // the mean: 0 +- 5 standard errors (1/sqrt(2e4))
    CHECK_FALSE(dominant_mode(fit));
    CHECK(fit_damped_modes(UniformSignal{0.0, k_dt, zero}).status == FitStatus::constant_signal);

    CHECK(std::string(to_string(FitStatus::no_mode)) == "no_mode");
    CHECK(std::string(to_string(FitStatus::non_finite)) == "non_finite");
}

TEST_CASE("a 20 000-sample fit succeeds with automatic decimation", "[signal]") {
    // The fit runs once per case and degree of freedom in sweeps of thousands; its cost
    // (1.8 ms of CPU per fit, Release, g++ 12) is a benchmark figure, not a test.
    const std::vector<double> y =
        synth(k_dt, k_n, 0.5, {{2.3, -0.1, 0.6, 0.3}, {5.1, 0.3, 1.0, -1.0}}, 30.0, 2);
    std::size_t ok = 0;
    for (int i = 0; i < 10; ++i)
        ok += fit_damped_modes(UniformSignal{0.0, k_dt, y}).status == FitStatus::ok ? 1 : 0;
    CHECK(ok == 10);
}

TEST_CASE("envelope decay agrees with the pencil", "[signal]") {
    // Log decrement of one mode at 2.3 Hz. Noise-free: sigma within 1e-5 relative of the truth
    // and of the pencil, f within 1e-6 (errors seen: 8e-7 relative decaying; in the growing case
    // the offset estimate costs 7e-6 1/s, tolerance 2e-5 1/s there). 40 dB, largest errors over
    // seeds 1..100: |d sigma| 2.0e-4 (sigma = 0.4), 8e-5 (0.1), 5.7e-5 (0), 9.4e-5 1/s (-0.1);
    // f 6.7e-4; offset 1.2e-3; envelope - pencil 2.2e-4 1/s. Tolerances: max(0.5 % |sigma|,
    // 2e-4 1/s), f 2e-3, offset 5e-3, and the two methods within twice the tolerance.
    for (double sigma : {0.4, 0.1, 0.0, -0.1}) {
        for (double snr : {k_signal_inf, 40.0}) {
            INFO("sigma " << sigma << " SNR " << snr);
            const bool clean = !std::isfinite(snr);
            const std::vector<double> y = synth(k_dt, k_n, 0.5, {{2.3, sigma, 1.0, 0.3}}, snr, 13);
            const envelope_oracle::EnvelopeDecay e =
                envelope_oracle::fit_envelope_decay(UniformSignal{0.0, k_dt, y});
            REQUIRE(e.status == FitStatus::ok);
            const double tol = clean ? (sigma < 0.0 ? 2e-5 : std::max(1e-5 * sigma, 1e-7))
                                     : std::max(5e-3 * std::abs(sigma), 2e-4);
            CHECK(std::abs(e.decay_rate - sigma) < tol);
            CHECK(e.frequency_hz == Approx(2.3).epsilon(clean ? 1e-6 : 2e-3));
            CHECK(e.log_decrement == Approx(e.decay_rate / e.frequency_hz));
            CHECK(e.damping_ratio ==
                  Approx(e.decay_rate / std::hypot(e.decay_rate, 2.0 * k_pi * e.frequency_hz)));
            CHECK(std::abs(e.offset - 0.5) < (clean ? 2e-4 : 5e-3));
            CHECK(e.extrema >= 20);
            CHECK(e.decay_rate_std_error < 1e-3);
            const std::optional<DampedMode> m =
                dominant_mode(fit_damped_modes(UniformSignal{0.0, k_dt, y}));
            REQUIRE(m);
            CHECK(std::abs(e.decay_rate - m->decay_rate) < 2.0 * tol);
        }
    }
}

TEST_CASE("envelope decay: degenerate inputs and a given offset", "[signal]") {
    const std::vector<double> constant(1000, 2.0);
    CHECK(envelope_oracle::fit_envelope_decay(UniformSignal{0.0, k_dt, constant}).status ==
          FitStatus::constant_signal);
    // Fewer than 4 extrema: 1.5 periods (3 half cycles, the first and last dropped).
    const std::vector<double> short_y = synth(k_dt, 650, 0.0, {{2.3, 0.1, 1.0, 0.0}});
    const envelope_oracle::EnvelopeDecay e =
        envelope_oracle::fit_envelope_decay(UniformSignal{0.0, k_dt, short_y});
    CHECK(e.status == FitStatus::no_mode);
    CHECK(std::isnan(e.decay_rate));
    std::vector<double> y = synth(k_dt, k_n, 0.25, {{2.3, 0.4, 1.0, 0.3}});
    envelope_oracle::EnvelopeOptions given;
    given.offset = 0.25;
    const envelope_oracle::EnvelopeDecay g =
        envelope_oracle::fit_envelope_decay(UniformSignal{0.0, k_dt, y}, given);
    CHECK(g.offset == 0.25);
    CHECK(g.decay_rate == Approx(0.4).epsilon(1e-5));
    y[100] = std::numeric_limits<double>::quiet_NaN();
    CHECK(envelope_oracle::fit_envelope_decay(UniformSignal{0.0, k_dt, y}).status ==
          FitStatus::non_finite);
    CHECK(envelope_oracle::fit_envelope_decay(
              UniformSignal{0.0, k_dt, std::span<const double>(y.data(), 10)})
              .status == FitStatus::too_few_samples);
    CHECK(envelope_oracle::fit_envelope_decay(UniformSignal{0.0, 0.0, constant}).status ==
          FitStatus::invalid_argument);
}

TEST_CASE("steady value of a Wagner-like tail", "[signal]") {
    // y = c0 + c1/t + a small decaying oscillation over t in [2, 40] s, fit on [20, 40]:
    // c0 within 1e-4 (required); the oscillation (amplitude 1e-3 e^{-0.1 t}) is what limits it.
    std::vector<double> y(19001);
    const double t0 = 2.0, dt = 2e-3;
    for (std::size_t i = 0; i < y.size(); ++i) {
        const double t = t0 + dt * static_cast<double>(i);
        y[i] = 0.8 - 1.5 / t + 1e-3 * std::exp(-0.1 * t) * std::cos(2.0 * k_pi * 2.3 * t);
    }
    InverseTailOptions options;
    options.t_start = 20.0;
    const InverseTailFit fit = fit_inverse_tail(UniformSignal{t0, dt, y}, options);
    REQUIRE(fit.status == FitStatus::ok);
    CHECK(std::abs(fit.steady_value - 0.8) < 1e-4);
    REQUIRE(fit.coefficients.size() == 1);
    CHECK(fit.coefficients[0] == Approx(-1.5).epsilon(1e-2));
    CHECK(fit.samples == 10001);
    CHECK(fit.residual_rms < 1e-3);
    // The final value and the tail mean are farther off (1.5/40 = 0.0375): why the fit exists.
    CHECK(std::abs(final_value(UniformSignal{t0, dt, y}) - 0.8) > 0.03);

    // Without the oscillation the fit is exact (round-off, 1e-10).
    for (std::size_t i = 0; i < y.size(); ++i)
        y[i] = 0.8 - 1.5 / (t0 + dt * static_cast<double>(i));
    const InverseTailFit exact = fit_inverse_tail(UniformSignal{t0, dt, y}, options);
    CHECK(std::abs(exact.steady_value - 0.8) < 1e-10);
    CHECK(exact.coefficients[0] == Approx(-1.5).epsilon(1e-9));
}

TEST_CASE("steady value of Wagner's function needs the 1/s^2 term", "[signal]") {
    // Garrick's approximation of Wagner's function, phi(s) = (s + 2) / (s + 4) = 1 - 2/s + 8/s^2
    // - ..., with s = 2 U t / c the distance travelled in semichords (U = 10 m/s, c = 0.2 m).
    // Fit over s in [100, 200] (t in [1, 2] s): p = 1 leaves c0 off by ~5e-4 (the 8/s^2 term);
    // p = 2 brings it within 1e-4 (required) and p = 3 within 1e-5.
    const double u = 10.0, chord = 0.2, dt = 1e-4;
    std::vector<double> phi(20001);
    for (std::size_t i = 0; i < phi.size(); ++i) {
        const double s = 2.0 * u * dt * static_cast<double>(i) / chord;
        phi[i] = (s + 2.0) / (s + 4.0);
    }
    InverseTailOptions options;
    options.t_start = 1.0;
    double error[4] = {};
    for (int p = 1; p <= 3; ++p) {
        options.inverse_powers = p;
        const InverseTailFit fit = fit_inverse_tail(UniformSignal{0.0, dt, phi}, options);
        REQUIRE(fit.status == FitStatus::ok);
        REQUIRE(fit.coefficients.size() == static_cast<std::size_t>(p));
        error[p] = std::abs(fit.steady_value - 1.0);
    }
    CHECK(error[1] > 1e-4);
    CHECK(error[2] < 1e-4);
    CHECK(error[3] < 1e-5);
    // c1 in time units: -2/s = -2 c / (2 U t) = -(c / U) / t = -0.02 / t.
    options.inverse_powers = 3;
    CHECK(fit_inverse_tail(UniformSignal{0.0, dt, phi}, options).coefficients[0] ==
          Approx(-0.02).epsilon(0.02));
}

TEST_CASE("inverse tail: degenerate inputs", "[signal]") {
    const std::vector<double> constant(100, 4.0);
    InverseTailOptions options;
    const InverseTailFit c = fit_inverse_tail(UniformSignal{1.0, 0.1, constant}, options);
    CHECK(c.status == FitStatus::constant_signal);
    CHECK(c.steady_value == 4.0);
    // tau <= 0 samples are skipped: with t0 = -9.95 only 2 of 100 samples have t > 0.
    CHECK(fit_inverse_tail(UniformSignal{-9.95, 0.1, constant}, options).status ==
          FitStatus::too_few_samples);
    options.inverse_powers = 4;
    CHECK(fit_inverse_tail(UniformSignal{1.0, 0.1, constant}, options).status ==
          FitStatus::invalid_argument);
    options.inverse_powers = 1;
    std::vector<double> y(constant);
    y[50] = std::numeric_limits<double>::quiet_NaN();
    CHECK(fit_inverse_tail(UniformSignal{1.0, 0.1, y}, options).status == FitStatus::non_finite);
    options.non_finite = NonFinitePolicy::truncate;
    CHECK(fit_inverse_tail(UniformSignal{1.0, 0.1, y}, options).samples == 50);
}

TEST_CASE("final value, tail mean and peak deviation", "[signal]") {
    const std::vector<double> y = {1.0, 3.0, -4.0, 2.0, 2.5, 3.5};
    const UniformSignal s{10.0, 0.5, y};
    CHECK(final_value(s) == 3.5);
    CHECK(tail_mean(s, 1.0) == Approx((2.0 + 2.5 + 3.5) / 3.0)); // t >= 11.5: 3 samples
    CHECK(tail_mean(s, 0.0) == 3.5);
    CHECK(tail_mean(s, 100.0) == Approx(8.0 / 6.0));
    CHECK(std::isnan(tail_mean(s, -1.0)));
    const PeakDeviation p = peak_deviation(s, 1.0);
    CHECK(p.value == 5.0);
    CHECK(p.time == 11.0);
    CHECK(peak_deviation(s, 0.0).value == 4.0);

    const UniformSignal empty{0.0, 1.0, {}};
    CHECK(std::isnan(final_value(empty)));
    CHECK(std::isnan(tail_mean(empty, 1.0)));
    CHECK(std::isnan(peak_deviation(empty, 0.0).value));
    std::vector<double> bad(y);
    bad[1] = std::numeric_limits<double>::quiet_NaN();
    CHECK(std::isnan(peak_deviation(UniformSignal{0.0, 1.0, bad}, 0.0).value));
    CHECK(tail_mean(UniformSignal{0.0, 1.0, bad}, 1.0) == Approx(3.0)); // NaN outside window
    bad[1] = std::numeric_limits<double>::infinity();
    CHECK(peak_deviation(UniformSignal{0.0, 1.0, bad}, 0.0).value == k_signal_inf);
    CHECK(std::isnan(tail_mean(UniformSignal{0.0, 1.0, bad}, 10.0)));
}

TEST_CASE("significant bandwidth: the highest significant peak of the Welch periodogram",
          "[signal]") {
    // Two decaying modes at 2.3 and 7.1 Hz, 30 dB: the answer is the 7.1 Hz bin, within one bin
    // width 1 / (4096 dt) = 0.244 Hz. White noise alone has no significant peak (a bin above 30
    // x the median has probability <= 2^-30).
    const std::vector<double> y =
        synth(k_dt, k_n, 0.5, {{2.3, 0.1, 1.0, 0.3}, {7.1, 0.2, 0.3, 1.0}}, 30.0, 5);
    CHECK(std::abs(significant_bandwidth(y, k_dt) - 7.1) <= 1.0 / (4096 * k_dt));
    std::vector<double> noise(k_n, 0.0);
    add_white_noise(noise, 1.0, 7);
    CHECK(significant_bandwidth(noise, k_dt) == 0.0);
    // A short record (one segment of 2^k >= n samples): bin width 1 / (128 dt) = 7.8 Hz.
    const std::vector<double> short_y = synth(k_dt, 100, 0.0, {{40.0, 0.0, 1.0, 0.0}}, 40.0, 3);
    CHECK(std::abs(significant_bandwidth(short_y, k_dt) - 40.0) <= 1.0 / (128 * k_dt));
}
