// The direct Cauchy sum's cache tiling (targets in tiles of up to 256, sources in blocks of
// 1024) at sizes where several tiles and blocks and their remainders occur, against the plain
// reference loop on sampled targets (the pattern of exafmm-t's tests/p2p_laplace.cpp):
// equal to 1e-12 relative to the sum of |terms| of each target, as the model requires; and
// bit-identical whatever the thread count and hence the tile size.
#include "wakesweep/model/vortex_sums.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {
struct Cloud {
    std::vector<double> re, im, g;
    PointsView view() const { return {re.data(), im.data(), re.size()}; }
};
Cloud cloud(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Cloud c;
    for (std::size_t i = 0; i < n; ++i) {
        c.re.push_back(10.0 * u(rng));
        c.im.push_back(u(rng));
        c.g.push_back(u(rng));
    }
    return c;
}
double abs_terms(double tr, double ti, const Cloud& s) {
    double a = 0;
    for (std::size_t j = 0; j < s.re.size(); ++j) {
        const double r = std::hypot(tr - s.re[j], ti - s.im[j]);
        if (r > 0) a += std::abs(s.g[j]) / r;
    }
    return a;
}
} // namespace

TEST_CASE("tiled direct sum equals the reference at large N", "[kernel]") {
    // 200 003 sources: 196 blocks of 1024 and a remainder; 1027 targets: four full tiles of
    // 256 and three single targets. The targets include 60 of the sources (skipped pairs).
    const Cloud src = cloud(200003, 21);
    Cloud tgt = cloud(1027, 22);
    for (std::size_t i = 0; i < 60; ++i) {
        tgt.re[17 * i] = src.re[3331 * i];
        tgt.im[17 * i] = src.im[3331 * i];
    }
    std::vector<double> fr(1027), fi(1027);
    cauchy_sum(tgt.view(), src.view(), src.g.data(), fr.data(), fi.data(), {2});
    std::vector<std::size_t> sample;
    for (std::size_t i = 0; i < 1027; i += 17) sample.push_back(i);
    for (std::size_t i : {255u, 256u, 511u, 512u, 1023u, 1024u, 1025u, 1026u}) sample.push_back(i);
    for (std::size_t i : sample) {
        double rr = 0, ri = 0;
        cauchy_sum_reference({tgt.re.data() + i, tgt.im.data() + i, 1}, src.view(), src.g.data(),
                             &rr, &ri);
        const double scale = abs_terms(tgt.re[i], tgt.im[i], src);
        INFO("target " << i << ", ISA " << cauchy_sum_isa());
        REQUIRE(std::abs(fr[i] - rr) <= 1e-12 * scale);
        REQUIRE(std::abs(fi[i] - ri) <= 1e-12 * scale);
    }
}

TEST_CASE("tiled direct sum is bit-identical for 1, 2 and 3 threads", "[kernel]") {
    // 600 targets: tiles of 152 on one thread, 76 on two, 52 on three; 20 000 sources.
    const Cloud src = cloud(20000, 5);
    const Cloud tgt = cloud(600, 6);
    std::vector<double> r1(600), i1(600), r2(600), i2(600), r3(600), i3(600);
    cauchy_sum(tgt.view(), src.view(), src.g.data(), r1.data(), i1.data(), {1});
    cauchy_sum(tgt.view(), src.view(), src.g.data(), r2.data(), i2.data(), {2});
    cauchy_sum(tgt.view(), src.view(), src.g.data(), r3.data(), i3.data(), {3});
    CHECK(r1 == r2);
    CHECK(i1 == i2);
    CHECK(r1 == r3);
    CHECK(i1 == i3);
}

// The FMM near-field kernel (targets in SIMD lanes, sources of several ranges broadcast): every
// target count from 1 to 40 (the group remainders of every build: 16 targets per group with
// AVX-512, 8 otherwise) against the reference over the union of its ranges (empty, length-1 and
// odd ranges, one target on a source: that term is skipped), 1e-12 of sum |terms| as the model
// requires; adds to what it is given; and a target's sum does not depend on the group it is in
// (the first target alone gives the bits it gets among 37). Tagged [fmm]: ctest runs it again
// with each lower instruction set forced (unit/fmm_isa_*).
TEST_CASE("cauchy_sum_ranges_accumulate against the reference over its ranges", "[kernel][fmm]") {
    const Cloud src = cloud(700, 9);
    const std::vector<std::uint32_t> ranges = {3, 4, 10, 10, 20, 117, 300, 301, 350, 699};
    // The same sources as one contiguous cloud, for the reference.
    Cloud used;
    for (std::size_t k = 0; k < ranges.size(); k += 2)
        for (std::uint32_t j = ranges[k]; j < ranges[k + 1]; ++j) {
            used.re.push_back(src.re[j]), used.im.push_back(src.im[j]), used.g.push_back(src.g[j]);
        }
    Cloud tgt = cloud(40, 10);
    tgt.re[5] = src.re[400], tgt.im[5] = src.im[400]; // on a source of the last range
    std::vector<double> rr(40), ri(40);
    cauchy_sum_reference(tgt.view(), used.view(), used.g.data(), rr.data(), ri.data());
    for (std::size_t nt = 1; nt <= 40; ++nt) {
        std::vector<double> ar(nt, 1.5), ai(nt, -2.5);
        cauchy_sum_ranges_accumulate({tgt.re.data(), tgt.im.data(), nt}, src.re.data(),
                                     src.im.data(), src.g.data(), ranges.data(), ranges.size() / 2,
                                     ar.data(), ai.data());
        for (std::size_t i = 0; i < nt; ++i) {
            INFO("targets " << nt << ", target " << i << ", ISA " << cauchy_sum_isa());
            const double scale = abs_terms(tgt.re[i], tgt.im[i], used) + 2.5;
            REQUIRE(std::isfinite(ar[i]));
            REQUIRE(std::abs(ar[i] - (rr[i] + 1.5)) <= 1e-12 * scale);
            REQUIRE(std::abs(ai[i] - (ri[i] - 2.5)) <= 1e-12 * scale);
        }
    }
    std::vector<double> a1(1, 0.0), b1(1, 0.0), a37(37, 0.0), b37(37, 0.0);
    cauchy_sum_ranges_accumulate({tgt.re.data(), tgt.im.data(), 1}, src.re.data(), src.im.data(),
                                 src.g.data(), ranges.data(), ranges.size() / 2, a1.data(),
                                 b1.data());
    cauchy_sum_ranges_accumulate({tgt.re.data() + 36, tgt.im.data() + 36, 1}, src.re.data(),
                                 src.im.data(), src.g.data(), ranges.data(), ranges.size() / 2,
                                 a37.data() + 36, b37.data() + 36);
    std::vector<double> c37(37, 0.0), d37(37, 0.0);
    cauchy_sum_ranges_accumulate({tgt.re.data(), tgt.im.data(), 37}, src.re.data(), src.im.data(),
                                 src.g.data(), ranges.data(), ranges.size() / 2, c37.data(),
                                 d37.data());
    CHECK(a1[0] == c37[0]);
    CHECK(b1[0] == d37[0]);
    CHECK(a37[36] == c37[36]);
    CHECK(b37[36] == d37[36]);
}
