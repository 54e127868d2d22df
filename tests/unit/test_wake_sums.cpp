// wake_sums (both sums of a wake evaluation, one division per pair of vortices) against the
// reference loops it replaces (two cauchy_sum_reference calls, wake_sums_reference): equal to
// 1e-12 relative to the sum of |terms| of each target (the tolerance of the direct-sum kernel
// test, test_vortex_sums.cpp), pairs with coincident vortices skipped as there, and
// bit-identical for any number of threads.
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
    // Sizes about the block size (256) and the group of four, one and several blocks.
    for (std::size_t n : {1u, 2u, 5u, 255u, 256u, 257u, 1000u, 3001u})
        check_against_reference(make_wake(n, 5u + static_cast<unsigned>(n)), 2);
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
    const Wake w = make_wake(2900, 9u); // 12 blocks: the parallel path, uneven tasks
    const std::size_t n = w.re.size();
    std::vector<double> a[4], b[4];
    for (auto* v : {a, b})
        for (int k = 0; k < 4; ++k) v[k].assign(n, 0.0);
    wake_sums(w.view(), w.g.data(), k_R, a[0].data(), a[1].data(), a[2].data(), a[3].data(), 1);
    for (int threads : {2, 3}) {
        WakeSumsWorkspace ws; // and a reused workspace gives the same
        for (int rep = 0; rep < 2; ++rep) {
            wake_sums(w.view(), w.g.data(), k_R, b[0].data(), b[1].data(), b[2].data(), b[3].data(),
                      threads, &ws);
            for (int k = 0; k < 4; ++k) REQUIRE(a[k] == b[k]);
        }
    }
}
