// The fast Cauchy-sum kernel against the plain reference loop (the pattern of exafmm-t's
// tests/p2p_laplace.cpp): equal to 1e-12 relative to the sum of |terms| of each target, and
// bit-identical for any number of threads (a case must not depend on its scheduling).
#include "wakesweep/model/vortex_sums.hpp"

#include <catch2/catch.hpp>

#include <cmath>
#include <complex>
#include <random>
#include <vector>

using namespace wakesweep::model;

namespace {
struct Cloud {
    std::vector<double> re, im, g;
    PointsView view() const { return {re.data(), im.data(), re.size()}; }
};
Cloud make_cloud(std::size_t n, unsigned seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Cloud c;
    for (std::size_t i = 0; i < n; ++i) {
        // a rolled-up sheet plus scatter: near pairs and far pairs both occur
        const double s = 6.0 * static_cast<double>(i) / static_cast<double>(n);
        c.re.push_back(s + 0.3 * std::cos(8 * s) * std::exp(-s) + 0.01 * u(rng));
        c.im.push_back(0.3 * std::sin(8 * s) * std::exp(-s) + 0.01 * u(rng));
        c.g.push_back(u(rng));
    }
    return c;
}
double abs_terms(double tr, double ti, const Cloud& s, std::size_t skip_equal = 1) {
    double a = 0;
    for (std::size_t j = 0; j < s.re.size(); ++j) {
        const double r = std::hypot(tr - s.re[j], ti - s.im[j]);
        if (r > 0 || skip_equal == 0) a += std::abs(s.g[j]) / r;
    }
    return a;
}
} // namespace

TEST_CASE("fast Cauchy sum equals the reference to 1e-12", "[kernel]") {
    for (std::size_t n : {1u, 3u, 4u, 5u, 97u, 1000u, 2051u}) {
        const Cloud src = make_cloud(n, 7u + static_cast<unsigned>(n));
        const Cloud tgt = make_cloud(n + 3, 11u + static_cast<unsigned>(n));
        for (const Cloud* targets : {&src, &tgt}) { // self-interaction (skipped pairs) and disjoint
            const std::size_t nt = targets->re.size();
            std::vector<double> fr(nt), fi(nt), rr(nt), ri(nt);
            cauchy_sum(targets->view(), src.view(), src.g.data(), fr.data(), fi.data());
            cauchy_sum_reference(targets->view(), src.view(), src.g.data(), rr.data(), ri.data());
            for (std::size_t i = 0; i < nt; ++i) {
                const double scale = abs_terms(targets->re[i], targets->im[i], src);
                INFO("n = " << n << ", target " << i << ", ISA " << cauchy_sum_isa());
                REQUIRE(std::abs(fr[i] - rr[i]) <= 1e-12 * scale);
                REQUIRE(std::abs(fi[i] - ri[i]) <= 1e-12 * scale);
            }
        }
    }
}

TEST_CASE("Cauchy sum is bit-identical for 1 and 2 threads", "[kernel]") {
    const Cloud c = make_cloud(4003, 3); // large enough to take the parallel path
    std::vector<double> a_re(c.re.size()), a_im(c.re.size()), b_re(c.re.size()), b_im(c.re.size());
    cauchy_sum(c.view(), c.view(), c.g.data(), a_re.data(), a_im.data(), {1});
    cauchy_sum(c.view(), c.view(), c.g.data(), b_re.data(), b_im.data(), {2});
    REQUIRE(a_re == b_re);
    REQUIRE(a_im == b_im);
}

TEST_CASE("Cauchy sum of one source is gamma / (t - s)", "[kernel]") {
    const double sr[] = {0.5}, si[] = {-0.25}, g[] = {2.0};
    const double tr[] = {1.5, 0.5}, ti[] = {0.75, -0.25};
    double outr[2], outi[2];
    cauchy_sum({tr, ti, 2}, {sr, si, 1}, g, outr, outi);
    const std::complex<double> expect =
        2.0 / (std::complex<double>(1.5, 0.75) - std::complex<double>(0.5, -0.25));
    CHECK(outr[0] == Approx(expect.real()).epsilon(1e-15));
    CHECK(outi[0] == Approx(expect.imag()).epsilon(1e-15));
    // a target on the source: the pair is skipped, not infinite
    CHECK(outr[1] == 0.0);
    CHECK(outi[1] == 0.0);
}
