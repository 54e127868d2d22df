// The fast multipole method of model/fmm.hpp against the plain reference loop
// (cauchy_sum_reference), on uniform, wake-like (a rolled-up spiral, a wavy sheet and the
// images of both inside the circle, as the model's two sums see them), clustered (nested
// Gaussian clusters over six decades) and degenerate point sets.
//
// Reference for the tolerance: fmm.hpp states (from the neglected terms of the M2L double
// series, Greengard & Rokhlin 1987) that at every target
//   |fmm(t_i) - exact(t_i)| <= tolerance * sum_j |gamma_j / (t_i - s_j)|
// up to rounding. The tests require that bound with a rounding allowance of 2e-14 (about
// 100 ulp: the near-field sums and the translations each round at ~1e-16 relative to
// sum |terms|), checked on sampled targets so that the reference stays cheap.
#include "wakesweep/model/fmm.hpp"
#include "wakesweep/model/observer.hpp"
#include "wakesweep/model/simulation.hpp"
#include "wakesweep/model/vortex_sums.hpp"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <complex>
#include <random>
#include <string>
#include <vector>

using namespace wakesweep::model;

namespace {

constexpr double k_rounding = 2.0e-14; // allowance relative to sum |terms|

struct Points {
    std::vector<double> re, im, g;
    PointsView view() const { return {re.data(), im.data(), re.size()}; }
    std::size_t size() const { return re.size(); }
    void add(double x, double y, double gamma) {
        re.push_back(x), im.push_back(y), g.push_back(gamma);
    }
};

Points uniform(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Points p;
    for (std::size_t i = 0; i < n; ++i) p.add(u(rng), u(rng), u(rng));
    return p;
}

// A starting-vortex spiral and a wavy sheet behind it, circle-plane like (outside |z| = R).
Points wake(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Points p;
    const std::size_t n_spiral = n / 3;
    for (std::size_t i = 0; i < n_spiral; ++i) {
        const double s = static_cast<double>(i) / static_cast<double>(n_spiral);
        const double th = 30.0 * std::sqrt(s), r = 0.01 + 0.4 * s;
        p.add(8.0 + r * std::cos(th), 0.3 + r * std::sin(th), -0.02 * (1.0 + 0.1 * u(rng)));
    }
    for (std::size_t i = n_spiral; i < n; ++i) {
        const double s = static_cast<double>(i - n_spiral) / static_cast<double>(n - n_spiral);
        const double x = 0.3 + 7.5 * s;
        p.add(x, 0.2 * std::sin(3.0 * x) * s, 0.01 * std::cos(3.0 * x) + 1e-3 * u(rng));
    }
    return p;
}

// Images R^2 / conj(z) of the points, strengths reversed (the model's image system).
Points images(const Points& w, double R) {
    Points p;
    for (std::size_t i = 0; i < w.size(); ++i) {
        const std::complex<double> z(w.re[i], w.im[i]);
        const std::complex<double> img = R * R / std::conj(z);
        p.add(img.real(), img.imag(), -w.g[i]);
    }
    return p;
}

Points concat(const Points& a, const Points& b) {
    Points p = a;
    for (std::size_t i = 0; i < b.size(); ++i) p.add(b.re[i], b.im[i], b.g[i]);
    return p;
}

// Nested Gaussian clusters with widths 1 ... 1e-6 at different centres.
Points clustered(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> nd(0.0, 1.0);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Points p;
    for (std::size_t i = 0; i < n; ++i) {
        const int c = static_cast<int>(i % 7);
        const double w = std::pow(10.0, -static_cast<double>(c));
        const double cx = (c % 2 == 0 ? 1.0 : -1.0) * 0.3 * c, cy = 0.1 * c;
        p.add(cx + w * nd(rng), cy + w * nd(rng), u(rng));
    }
    return p;
}

// The reference sums and sum |terms| at about `samples` targets.
struct Reference {
    std::vector<std::size_t> index;
    std::vector<double> re, im, terms;
    Reference(const Points& targets, const Points& sources, std::size_t samples = 64) {
        const std::size_t nt = targets.size();
        const std::size_t step = std::max<std::size_t>(1, nt / samples);
        for (std::size_t i = 0; i < nt; i += step) {
            double rr = 0, ri = 0, t = 0;
            const PointsView one{targets.re.data() + i, targets.im.data() + i, 1};
            cauchy_sum_reference(one, sources.view(), sources.g.data(), &rr, &ri);
            for (std::size_t j = 0; j < sources.size(); ++j) {
                const double dx = targets.re[i] - sources.re[j], dy = targets.im[i] - sources.im[j];
                const double r2 = dx * dx + dy * dy;
                if (r2 > 0) t += std::abs(sources.g[j]) / std::sqrt(r2);
            }
            index.push_back(i), re.push_back(rr), im.push_back(ri), terms.push_back(t);
        }
    }
};

struct Check {
    double worst_ratio = 0; // max over sampled targets of |error| / (sum |terms|)
    bool ok = true;
};

// ok when every sampled target meets |error| <= (tolerance + k_rounding) sum |terms|.
Check compare(const Reference& ref, const std::vector<double>& out_re,
              const std::vector<double>& out_im, double tolerance) {
    Check c;
    for (std::size_t k = 0; k < ref.index.size(); ++k) {
        const std::size_t i = ref.index[k];
        const double err = std::hypot(out_re[i] - ref.re[k], out_im[i] - ref.im[k]);
        if (ref.terms[k] == 0) {
            c.ok = c.ok && err == 0.0;
            continue;
        }
        c.worst_ratio = std::max(c.worst_ratio, err / ref.terms[k]);
        if (err > (tolerance + k_rounding) * ref.terms[k]) c.ok = false;
    }
    return c;
}

Check compare(const Points& targets, const Points& sources, const std::vector<double>& out_re,
              const std::vector<double>& out_im, double tolerance, std::size_t samples = 64) {
    return compare(Reference(targets, sources, samples), out_re, out_im, tolerance);
}

struct Result {
    std::vector<double> re, im;
    FmmStats stats;
};

Result run_fmm(const Points& targets, const Points& sources, double tolerance, int threads = 0,
               FmmWorkspace* ws = nullptr) {
    Result r;
    r.re.assign(targets.size(), -1.0);
    r.im.assign(targets.size(), -1.0);
    FmmOptions o;
    o.tolerance = tolerance;
    o.threads = threads;
    fmm_cauchy_sum(targets.view(), sources.view(), sources.g.data(), r.re.data(), r.im.data(), o,
                   ws, &r.stats);
    return r;
}

} // namespace

TEST_CASE("FMM meets its error bound on uniform, wake-like and clustered sets", "[fmm]") {
    for (std::size_t n : {500u, 5000u, 30000u}) {
        const Points uni = uniform(n, 1u + static_cast<unsigned>(n));
        const Points wk = wake(n, 2u + static_cast<unsigned>(n));
        const Points img = images(wk, 0.25);
        const Points wake_and_images = concat(wk, img);
        const Points cl = clustered(n, 3u + static_cast<unsigned>(n));
        struct Set {
            const char* name;
            const Points* targets;
            const Points* sources;
        };
        // The model's two sums: vortices against vortices and images, images against vortices.
        const Set sets[] = {{"uniform", &uni, &uni},
                            {"wake velocities", &wk, &wake_and_images},
                            {"image sums", &img, &wk},
                            {"clustered", &cl, &cl}};
        for (const Set& s : sets) {
            const Reference ref(*s.targets, *s.sources);
            for (double tol : {1e-4, 1e-8, 1e-12}) {
                const Result r = run_fmm(*s.targets, *s.sources, tol);
                const Check c = compare(ref, r.re, r.im, tol);
                INFO(s.name << ", N = " << n << ", tolerance " << tol
                            << ": worst |error| / sum|terms| = " << c.worst_ratio << ", terms "
                            << r.stats.order << ", M2L " << r.stats.m2l);
                CHECK(c.ok);
            }
        }
    }
}

TEST_CASE("FMM error and work follow the requested tolerance", "[fmm]") {
    // The tolerance is a real parameter: a loose one gives a larger error and fewer terms, a
    // tight one a smaller error (not only a bound that holds because the error is always
    // tiny). Factor 1e3: the bound at 1e-4 and 1e-12 differs by 1e8.
    const Points p = uniform(20000, 5);
    const Result loose = run_fmm(p, p, 1e-4);
    const Result tight = run_fmm(p, p, 1e-12);
    const Reference ref(p, p, 200);
    const Check cl = compare(ref, loose.re, loose.im, 1e-4);
    const Check ct = compare(ref, tight.re, tight.im, 1e-12);
    INFO("worst |error| / sum|terms|: " << cl.worst_ratio << " at 1e-4, " << ct.worst_ratio
                                        << " at 1e-12");
    CHECK(cl.ok);
    CHECK(ct.ok);
    CHECK(cl.worst_ratio > 1e3 * ct.worst_ratio);
    CHECK(loose.stats.order < tight.stats.order);
    CHECK(loose.stats.m2l > 0);
    CHECK(tight.stats.m2l > 0);
}

TEST_CASE("FMM is bit-identical for 1 and 2 threads and with a reused workspace", "[fmm]") {
    const Points w = wake(20000, 9);
    const Points src = concat(w, images(w, 0.25));
    const Result one = run_fmm(w, src, 1e-10, 1);
    FmmWorkspace ws;
    const Result two = run_fmm(w, src, 1e-10, 2, &ws);
    CHECK(one.re == two.re);
    CHECK(one.im == two.im);
    // The workspace held buffers for a larger problem: reused for a smaller one, then again.
    const Points u = uniform(3000, 4);
    const Result small_fresh = run_fmm(u, u, 1e-6, 2);
    const Result small_reused = run_fmm(u, u, 1e-6, 2, &ws);
    CHECK(small_fresh.re == small_reused.re);
    CHECK(small_fresh.im == small_reused.im);
    const Result again = run_fmm(w, src, 1e-10, 1, &ws);
    CHECK(again.re == one.re);
    CHECK(again.im == one.im);
    CHECK(ws.bytes() > 0);
}

TEST_CASE("FMM on degenerate point sets", "[fmm]") {
    SECTION("no sources gives zeros, no targets does nothing") {
        const Points t = uniform(10, 1);
        Points none;
        const Result r = run_fmm(t, none, 1e-10);
        CHECK(std::all_of(r.re.begin(), r.re.end(), [](double v) { return v == 0.0; }));
        CHECK(std::all_of(r.im.begin(), r.im.end(), [](double v) { return v == 0.0; }));
        const Result e = run_fmm(none, t, 1e-10);
        CHECK(e.re.empty());
    }
    SECTION("coincident sources, targets on sources skipped") {
        Points s;
        for (int i = 0; i < 1000; ++i) s.add(0.5, -0.25, 1e-3 * (i % 3 == 0 ? 2.0 : -0.5));
        Points t;
        t.add(0.5, -0.25, 0.0);
        t.add(1.5, 0.75, 0.0);
        const Result r = run_fmm(t, s, 1e-12);
        double gsum = 0;
        for (double g : s.g) gsum += g;
        CHECK(r.re[0] == 0.0);
        CHECK(r.im[0] == 0.0);
        const std::complex<double> expect = gsum / std::complex<double>(1.0, 1.0);
        CHECK(r.re[1] == Approx(expect.real()).epsilon(1e-12));
        CHECK(r.im[1] == Approx(expect.imag()).epsilon(1e-12));
    }
    SECTION("collinear points, a geometric progression down to 2^-60, a huge dynamic range") {
        Points line, geo, range;
        std::mt19937_64 rng(3);
        std::uniform_real_distribution<double> u(-1.0, 1.0);
        for (int i = 0; i < 4000; ++i) line.add(0.25 * i, 0.0, u(rng));
        for (int i = 0; i < 61; ++i)
            for (int k = 0; k < 40; ++k)
                geo.add(std::ldexp(1.0 + 0.01 * k, -i), std::ldexp(0.5, -i), u(rng));
        for (int i = 0; i < 3000; ++i)
            range.add(std::pow(10.0, 8.0 * u(rng)) * u(rng), 1e-6 * u(rng), u(rng));
        for (const Points* p : {&line, &geo, &range}) {
            const Result r = run_fmm(*p, *p, 1e-10);
            const Check c = compare(*p, *p, r.re, r.im, 1e-10, 400);
            INFO("worst |error| / sum|terms| = " << c.worst_ratio << ", depth "
                                                 << r.stats.target_depth);
            CHECK(c.ok);
        }
    }
}

TEST_CASE("vortex_sum dispatches by kind, auto follows fmm_preferred", "[fmm][kernel]") {
    const Points p = wake(6000, 12); // above the crossover (fmm_preferred)
    const std::size_t n = p.size();
    std::vector<double> dr(n), di(n), fr(n), fi(n), ar(n), ai(n), rr(n), ri(n);
    KernelOptions o;
    o.kind = KernelKind::direct;
    vortex_sum(p.view(), p.view(), p.g.data(), dr.data(), di.data(), o);
    o.kind = KernelKind::fmm;
    o.fmm_tolerance = 1e-9;
    vortex_sum(p.view(), p.view(), p.g.data(), fr.data(), fi.data(), o);
    o.kind = KernelKind::automatic;
    vortex_sum(p.view(), p.view(), p.g.data(), ar.data(), ai.data(), o);
    o.kind = KernelKind::reference;
    const Points few = uniform(50, 2);
    std::vector<double> r1(50), i1(50), r2(50), i2(50);
    vortex_sum(few.view(), p.view(), p.g.data(), r1.data(), i1.data(), o);
    cauchy_sum_reference(few.view(), p.view(), p.g.data(), r2.data(), i2.data());
    CHECK(r1 == r2);
    CHECK(i1 == i2);
    CHECK(compare(p, p, fr, fi, 1e-9).ok);
    CHECK(compare(p, p, dr, di, 1e-12).ok);
    REQUIRE(fmm_preferred(n, n));
    CHECK(ar == fr); // auto at this size is the FMM, bit for bit
    CHECK(ai == fi);
    // auto below the crossover is the direct sum, bit for bit
    const Points s = uniform(400, 8);
    REQUIRE_FALSE(fmm_preferred(s.size(), s.size()));
    o.kind = KernelKind::automatic;
    std::vector<double> sr(400), si(400), tr(400), ti(400);
    vortex_sum(s.view(), s.view(), s.g.data(), sr.data(), si.data(), o);
    cauchy_sum(s.view(), s.view(), s.g.data(), tr.data(), ti.data());
    CHECK(sr == tr);
    CHECK(si == ti);
    // the rule depends on the sizes only and is monotone in them
    CHECK_FALSE(fmm_preferred(0, 1000000));
    bool before = false;
    for (std::size_t m = 100; m < 1000000; m = m * 3 / 2) {
        const bool now = fmm_preferred(m, 2 * m);
        CHECK((now || !before));
        before = now;
    }
    CHECK(before);
}

namespace {
struct LoadHistory final : Observer {
    std::vector<HistorySample> rows;
    std::vector<double> x, z; // last wake snapshot
    void history(const HistorySample& s) override { rows.push_back(s); }
    void wake(const WakeSnapshot& w) override {
        x.assign(w.x.begin(), w.x.end());
        z.assign(w.z.begin(), w.z.end());
    }
};

// Sudden start at 1 deg (the Wagner case of the validation suite), 500 steps and vortices.
LoadHistory run_case(KernelKind kind, double tolerance) {
    CaseSpec spec;
    spec.flow.u_inf = 20.0;
    spec.motion.initial.alpha_deg = 1.0;
    spec.solver.dt = 2.0e-3;
    spec.solver.t_end = 1.0;
    spec.solver.kernel = kind;
    spec.solver.fmm_tolerance = tolerance;
    spec.output.wake_every = 0;
    LoadHistory obs;
    Simulation sim(spec);
    const CaseOutcome out = sim.run(obs);
    REQUIRE(out.status == CaseStatus::completed);
    return obs;
}
} // namespace

TEST_CASE("a case run with the FMM matches the same case with the direct sum", "[fmm][model]") {
    // Each FMM velocity errs by at most fmm_tolerance of its sum |terms| (the bound above),
    // of the order of u_inf; over t_end the vortex positions then drift apart by at most about
    // tolerance * u_inf * t_end, and the loads (sums over the wake) by tolerance relative.
    // Measured (600 steps): positions 1.7e-9 m at 1e-6 and 9e-13 m at 1e-10; loads 1e-13
    // and 2e-15.
    // (A rolled-up wake is chaotic: at 3 deg or in pitch a mere change of summation order,
    // reference against direct, moves the loads by 1e-7 within a second, docs/performance.md;
    // so the case is the gentle Wagner start.)
    const LoadHistory d = run_case(KernelKind::direct, 1e-6);
    for (double tol : {1e-6}) { // loose enough for the FMM's errors to show
        const LoadHistory f = run_case(KernelKind::fmm, tol);
        REQUIRE(d.rows.size() == f.rows.size());
        REQUIRE(d.x.size() == f.x.size());
        REQUIRE(d.x.size() > 400);
        double fn_max = 0, m_max = 0, g_max = 0, dfn = 0, dm = 0, dg = 0, dpos = 0;
        for (std::size_t k = 0; k < d.rows.size(); ++k) {
            fn_max = std::max(fn_max, std::abs(d.rows[k].Fn));
            m_max = std::max(m_max, std::abs(d.rows[k].M));
            g_max = std::max(g_max, std::abs(d.rows[k].Gamma_b));
            dfn = std::max(dfn, std::abs(d.rows[k].Fn - f.rows[k].Fn));
            dm = std::max(dm, std::abs(d.rows[k].M - f.rows[k].M));
            dg = std::max(dg, std::abs(d.rows[k].Gamma_b - f.rows[k].Gamma_b));
        }
        for (std::size_t j = 0; j < d.x.size(); ++j)
            dpos = std::max(dpos, std::hypot(d.x[j] - f.x[j], d.z[j] - f.z[j]));
        INFO("tolerance " << tol << ": relative differences Fn " << dfn / fn_max << ", M "
                          << dm / m_max << ", Gamma_b " << dg / g_max << "; positions " << dpos
                          << " m");
        CHECK(dfn <= tol * fn_max);
        CHECK(dm <= tol * m_max);
        CHECK(dg <= tol * g_max);
        CHECK(dpos <= tol * 20.0 * 1.0);
        CHECK(dpos > 0.0); // the two runs did use different kernels
    }
}
