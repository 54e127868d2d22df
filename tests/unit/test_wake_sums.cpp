// wake_sums (both sums of a wake evaluation: vortex pairs, image sums by expansions about the
// circle centre with directly summed pairs near the circle) against the reference loops it replaces
// (two cauchy_sum_reference calls, wake_sums_reference): equal to 1e-12 relative to the sum of
// |terms| of each target (the tolerance of the direct-sum kernel test, test_vortex_sums.cpp), pairs
// with coincident vortices skipped as there, and bit-identical for any number of threads.
#include "wakesweep/model/wake_sums.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {
constexpr double k_R = 0.25;

struct Wake {
    std::vector<double> re, im, g;
    PointsView view() const { return {re.data(), im.data(), re.size()}; }
};

// A circle-plane wake: a sheet leaving the trailing edge (zeta = R) that rolls up, plus
// scatter, all outside |zeta| = R; near pairs (and, with `touching`, vortices next to the
// circle and to their neighbours' images) and far pairs both occur.
Wake make_wake(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Wake w;
    for (std::size_t i = 0; i < n; ++i) {
        const double s = 8.0 * static_cast<double>(i) / static_cast<double>(n);
        w.re.push_back(k_R * 1.02 + s + 0.3 * std::cos(8 * s) * (1 - std::exp(-s)) + 0.01 * u(rng));
        w.im.push_back(0.3 * std::sin(8 * s) * (1 - std::exp(-s)) + 0.01 * u(rng));
        w.g.push_back(u(rng));
    }
    return w;
}

// sum_j |G_j| (1/|z_i - z_j| + 1/|z_i - z_j'|) and sum_j |G_j| / |z_i' - z_j|.
void scales(const Wake& w, std::size_t i, double& sk, double& st) {
    sk = st = 0;
    const double zr = w.re[i], zi = w.im[i];
    const double m = k_R * k_R / (zr * zr + zi * zi), ir = m * zr, ii = m * zi;
    for (std::size_t j = 0; j < w.re.size(); ++j) {
        const double mj = k_R * k_R / (w.re[j] * w.re[j] + w.im[j] * w.im[j]);
        const double d = std::hypot(zr - w.re[j], zi - w.im[j]);
        if (d > 0) sk += std::abs(w.g[j]) / d;
        sk += std::abs(w.g[j]) / std::hypot(zr - mj * w.re[j], zi - mj * w.im[j]);
        st += std::abs(w.g[j]) / std::hypot(ir - w.re[j], ii - w.im[j]);
    }
}

Wake ring(std::size_t n, double d0, double d1, unsigned seed);

void check_against_reference(const Wake& w, int threads) {
    const std::size_t n = w.re.size();
    std::vector<double> kr(n), ki(n), tr(n), ti(n), Kr(n), Ki(n), Tr(n), Ti(n);
    wake_sums(w.view(), w.g.data(), k_R, kr.data(), ki.data(), tr.data(), ti.data(), threads);
    wake_sums_reference(w.view(), w.g.data(), k_R, Kr.data(), Ki.data(), Tr.data(), Ti.data());
    for (std::size_t i = 0; i < n; ++i) {
        double sk, st;
        scales(w, i, sk, st);
        INFO("n = " << n << ", vortex " << i << ", ISA " << cauchy_sum_isa());
        REQUIRE(std::abs(kr[i] - Kr[i]) <= 1e-12 * sk);
        REQUIRE(std::abs(ki[i] - Ki[i]) <= 1e-12 * sk);
        REQUIRE(std::abs(tr[i] - Tr[i]) <= 1e-12 * st);
        REQUIRE(std::abs(ti[i] - Ti[i]) <= 1e-12 * st);
    }
}
} // namespace

TEST_CASE("wake_sums equals the two reference sums to 1e-12", "[kernel][wake_sums]") {
    // Sizes about the block size (256), the tile of eight and the group of four, one and
    // several blocks. 63, 64, 65: about the size from which the image sums once used the
    // expansions (k_expand_min, removed); now the fused pass with AVX-512 and AVX2, the
    // expansions with the baseline build (from 60 on).
    for (std::size_t n : {1u, 2u, 5u, 63u, 64u, 65u, 255u, 256u, 257u, 1000u, 3001u})
        check_against_reference(make_wake(n, 5u + static_cast<unsigned>(n)), 2);
}

TEST_CASE("wake_sums on both sides of the fused-pass crossover", "[kernel][wake_sums]") {
    // wake_sums_fused_below() of the instruction set in use (90 / 70 / 60, set by
    // WAKESWEEP_ISA; ctest runs this file with each): below it T comes from the pair pass
    // ((F) of wake_sums.hpp), from it on from the expansions. Each side against the reference:
    // the rolled-up wake, vortices next to the circle (|H| small: the worst rounding of (F)),
    // and coincident vortices (d = 0 keeps its image term G_j / H_ij).
    const std::size_t c = wake_sums_fused_below();
    REQUIRE(c >= 16);
    for (std::size_t n : {c - 9, c - 1, c, c + 1, c + 8}) {
        check_against_reference(make_wake(n, 41u + static_cast<unsigned>(n)), 1);
        check_against_reference(ring(n, 1e-3, 0.5, 42u + static_cast<unsigned>(n)), 1);
        Wake w = make_wake(n - 2, 43u);
        for (int k = 0; k < 2; ++k)
            w.re.push_back(w.re[5]), w.im.push_back(w.im[5]), w.g.push_back(0.2);
        check_against_reference(w, 1);
    }
}

TEST_CASE("wake_sums at every count up to 40 and odd counts of far wakes", "[kernel][wake_sums]") {
    // The pair pass in tiles of 8 targets and groups of 4 (the last N % 8 one at a time), the
    // image groups of 8 and the moments in chunks of 8 powers: every remainder, on both sides
    // of each instruction set's fused-pass crossover (60-90), and the far-wake counts 150-450
    // with one and two blocks (a second block of 1 ... 193 vortices).
    for (std::size_t n = 1; n <= 40; ++n)
        check_against_reference(make_wake(n, 61u + static_cast<unsigned>(n)), 1);
    // (Seeds 1071 + n: with 71 + n, at n = 339 the reference loop itself is off by 8.1e-13 of
    // the scale at vortex 0 (1.02 R; a long-double sum: wake_sums 2.5e-13), so both this and the
    // earlier wake_sums differed from it by 1.06e-12.)
    for (std::size_t n = 151; n <= 449; n += 2)
        check_against_reference(make_wake(n, 1071u + static_cast<unsigned>(n)), 1);
    for (std::size_t n : {513u, 523u}) // three blocks, the parallel path (n^2 >= 2.5e5)
        check_against_reference(make_wake(n, 81u + static_cast<unsigned>(n)), 2);
}

TEST_CASE("wake_sums with more than 32 blocks of 256 (larger blocks)", "[kernel][wake_sums]") {
    check_against_reference(make_wake(9000, 17u), 2);
}

TEST_CASE("wake_sums skips coincident vortices as the reference does", "[kernel][wake_sums]") {
    Wake w = make_wake(300, 3u);
    // Vortex 7 twice more (the nascent vortex and the one just released share a point), and
    // one vortex next to the circle, whose image lies next to it.
    for (int k = 0; k < 2; ++k)
        w.re.push_back(w.re[7]), w.im.push_back(w.im[7]), w.g.push_back(0.3);
    w.re.push_back(k_R * 1.001), w.im.push_back(0.0), w.g.push_back(-0.2);
    check_against_reference(w, 1);
    const std::size_t n = w.re.size();
    std::vector<double> kr(n), ki(n), tr(n), ti(n);
    wake_sums(w.view(), w.g.data(), k_R, kr.data(), ki.data(), tr.data(), ti.data(), 1);
    for (std::size_t i = 0; i < n; ++i) {
        REQUIRE(std::isfinite(kr[i]));
        REQUIRE(std::isfinite(ti[i]));
    }
}

TEST_CASE("wake_sums is bit-identical for 1, 2 and 3 threads", "[kernel][wake_sums]") {
    for (const std::size_t n : {std::size_t{2900}, std::size_t{523}}) {
        // 12 blocks: the parallel path, uneven tasks; 3 blocks, the last of 11 vortices
        const Wake w = make_wake(n, 9u);
        std::vector<double> a[4], b[4];
        for (auto* v : {a, b})
            for (int k = 0; k < 4; ++k) v[k].assign(n, 0.0);
        wake_sums(w.view(), w.g.data(), k_R, a[0].data(), a[1].data(), a[2].data(), a[3].data(), 1);
        for (int threads : {2, 3}) {
            WakeSumsWorkspace ws; // and a reused workspace gives the same
            for (int rep = 0; rep < 2; ++rep) {
                wake_sums(w.view(), w.g.data(), k_R, b[0].data(), b[1].data(), b[2].data(),
                          b[3].data(), threads, &ws);
                for (int k = 0; k < 4; ++k) REQUIRE(a[k] == b[k]);
            }
        }
    }
}

namespace {
// n vortices at radii R (1 + delta) with delta log-uniform in [d0, d1], random angles.
Wake ring(std::size_t n, double d0, double d1, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0), g(-1.0, 1.0);
    Wake w;
    for (std::size_t i = 0; i < n; ++i) {
        const double r = k_R * (1 + d0 * std::pow(d1 / d0, u(rng))),
                     th = 6.283185307179586 * u(rng);
        w.re.push_back(r * std::cos(th)), w.im.push_back(r * std::sin(th)), w.g.push_back(g(rng));
    }
    return w;
}
void append(Wake& a, const Wake& b) {
    a.re.insert(a.re.end(), b.re.begin(), b.re.end());
    a.im.insert(a.im.end(), b.im.begin(), b.im.end());
    a.g.insert(a.g.end(), b.g.begin(), b.g.end());
}
} // namespace

TEST_CASE("wake_sums with vortices close to the circle (all pairs summed directly)",
          "[kernel][wake_sums]") {
    // 1.001 R ... 1.4 R: every pair has tau = R^2 / (|z_i| |z_j|) > 0.5, no expansion.
    check_against_reference(ring(700, 1e-3, 0.4, 21u), 2);
}

TEST_CASE("wake_sums with vortices very far from the circle", "[kernel][wake_sums]") {
    // 10 R ... 1e7 R (the last shell holds those beyond 2^31.5 R), with a few near ones.
    Wake w = ring(600, 9.0, 1e7, 22u);
    append(w, ring(40, 1e-3, 0.5, 23u));
    check_against_reference(w, 2);
}

TEST_CASE("wake_sums with every vortex in one shell", "[kernel][wake_sums]") {
    // 2.01 R ... 2.1 R: rho^2 in (0.227, 0.248), one shell; tau <= 0.248.
    check_against_reference(ring(500, 1.01, 1.1, 24u), 1);
}

TEST_CASE("wake_sums with a rolled-up wake at the trailing edge", "[kernel][wake_sums]") {
    // A starting vortex rolling up just behind the trailing edge (zeta = R): a spiral of 1200
    // vortices within 0.3 R of 1.15 R, the nearest 0.002 R from the circle, and its sheet.
    Wake w;
    std::mt19937_64 rng(25u);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (std::size_t i = 0; i < 1200; ++i) {
        const double s = static_cast<double>(i) / 1200.0;
        const double th = 30.0 * std::sqrt(s), r = 0.13 * k_R * (1 - s) + 1e-3 * k_R;
        w.re.push_back(1.15 * k_R + r * std::cos(th)), w.im.push_back(r * std::sin(th));
        w.g.push_back(-0.01 + 1e-3 * u(rng));
    }
    for (std::size_t i = 0; i < 800; ++i) { // the sheet from the trailing edge to the spiral
        const double s = static_cast<double>(i) / 800.0;
        w.re.push_back(k_R * (1.002 + 0.3 * s)), w.im.push_back(0.02 * k_R * std::sin(9 * s));
        w.g.push_back(2e-3 * u(rng));
    }
    check_against_reference(w, 2);
}

TEST_CASE("wake_sums after reserve does not reallocate and gives the same", "[kernel][wake_sums]") {
    const Wake w = make_wake(2000, 31u);
    WakeSumsWorkspace ws;
    ws.reserve(2000);
    const double* p[3] = {ws.src.data(), ws.col.data(), ws.sx.data()};
    std::vector<double> a[4], b[4];
    for (int k = 0; k < 4; ++k) a[k].assign(2000, 0.0), b[k].assign(2000, 0.0);
    for (std::size_t n : {1u, 100u, 257u, 1999u, 2000u}) {
        const PointsView v{w.re.data(), w.im.data(), n};
        wake_sums(v, w.g.data(), k_R, a[0].data(), a[1].data(), a[2].data(), a[3].data(), 1, &ws);
        wake_sums(v, w.g.data(), k_R, b[0].data(), b[1].data(), b[2].data(), b[3].data(), 1);
        for (int k = 0; k < 4; ++k) REQUIRE(a[k] == b[k]);
    }
    REQUIRE(p[0] == ws.src.data());
    REQUIRE(p[1] == ws.col.data());
    REQUIRE(p[2] == ws.sx.data());
    REQUIRE(ws.capacity == 2000);
    REQUIRE(wake_sums_capacity(KernelKind::direct, 5000) == 5000);
    REQUIRE(wake_sums_capacity(KernelKind::fmm, 5000) == 0);
    const std::size_t na = wake_sums_capacity(KernelKind::automatic, 5000);
    REQUIRE(!wake_fmm_preferred(na));
    REQUIRE(wake_fmm_preferred(na + 1));
}
