#include "wakesweep/study/doe.hpp"

#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace wakesweep::study {

namespace {

void require_finite(double value, const char* what) {
    if (!std::isfinite(value))
        throw std::invalid_argument(std::string(what) + " must be a finite number");
}

std::size_t count_argument(std::int64_t num) {
    if (num < 1) throw std::invalid_argument("the number of values must be at least 1");
    if (static_cast<std::uint64_t>(num) > k_max_generated)
        throw std::invalid_argument("at most " + std::to_string(k_max_generated) +
                                    " values may be generated");
    return static_cast<std::size_t>(num);
}

} // namespace

std::vector<double> linspace(double start, double stop, std::int64_t num) {
    require_finite(start, "the start");
    require_finite(stop, "the stop");
    const std::size_t n = count_argument(num);
    std::vector<double> out(n);
    if (n == 1) {
        out[0] = start;
        return out;
    }
    // numpy.linspace: step = delta / div, y = i * step + start, y[-1] = stop.
    const double step = (stop - start) / static_cast<double>(n - 1);
    for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<double>(i) * step + start;
    out[n - 1] = stop;
    return out;
}

std::vector<double> logspace(double start_exponent, double stop_exponent, std::int64_t num) {
    std::vector<double> out = linspace(start_exponent, stop_exponent, num);
    for (double& v : out) {
        v = std::pow(10.0, v);
        if (!std::isfinite(v) || v == 0.0)
            throw std::invalid_argument("10^exponent overflows or underflows a double");
    }
    return out;
}

std::vector<double> geomspace(double start, double stop, std::int64_t num) {
    require_finite(start, "the start");
    require_finite(stop, "the stop");
    if (start == 0.0 || stop == 0.0 || (start < 0.0) != (stop < 0.0))
        throw std::invalid_argument("the ends must be non-zero and of the same sign");
    const std::size_t n = count_argument(num);
    std::vector<double> out(n, start);
    if (n == 1) return out;
    const double ratio = stop / start;
    for (std::size_t i = 1; i + 1 < n; ++i)
        out[i] = start * std::pow(ratio, static_cast<double>(i) / static_cast<double>(n - 1));
    out[n - 1] = stop;
    return out;
}

std::vector<double> range_values(double start, double stop, double step) {
    require_finite(start, "the start");
    require_finite(stop, "the stop");
    require_finite(step, "the step");
    if (step == 0.0) throw std::invalid_argument("the step must not be zero");
    const double steps = (stop - start) / step;
    if (steps < -1e-9)
        throw std::invalid_argument("the step goes away from the stop: the range is empty");
    const double whole = std::floor(steps + 1e-9);
    if (whole + 1.0 > static_cast<double>(k_max_generated))
        throw std::invalid_argument("at most " + std::to_string(k_max_generated) +
                                    " values may be generated");
    const auto n = static_cast<std::size_t>(whole) + 1;
    std::vector<double> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = start + static_cast<double>(i) * step;
    return out;
}

std::vector<std::int64_t> range_integers(std::int64_t start, std::int64_t stop, std::int64_t step) {
    if (step == 0) throw std::invalid_argument("the step must not be zero");
    if ((step > 0 && stop < start) || (step < 0 && stop > start))
        throw std::invalid_argument("the step goes away from the stop: the range is empty");
    // |stop - start| / |step| in unsigned arithmetic: no overflow for any int64 arguments.
    const auto span = step > 0
                          ? static_cast<std::uint64_t>(stop) - static_cast<std::uint64_t>(start)
                          : static_cast<std::uint64_t>(start) - static_cast<std::uint64_t>(stop);
    const std::uint64_t stride =
        step > 0 ? static_cast<std::uint64_t>(step) : 0 - static_cast<std::uint64_t>(step);
    if (span / stride >= k_max_generated) // before the + 1, which could wrap around
        throw std::invalid_argument("at most " + std::to_string(k_max_generated) +
                                    " values may be generated");
    const std::uint64_t n = span / stride + 1;
    if (n > k_max_generated)
        throw std::invalid_argument("at most " + std::to_string(k_max_generated) +
                                    " values may be generated");
    std::vector<std::int64_t> out(n);
    for (std::uint64_t i = 0; i < n; ++i) out[i] = start + static_cast<std::int64_t>(i) * step;
    return out;
}

std::uint64_t splitmix64(std::uint64_t& state) {
    std::uint64_t z = (state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double uniform01(std::uint64_t& state) {
    return static_cast<double>(splitmix64(state) >> 11) * 0x1.0p-53;
}

std::uint64_t lhs_stream_seed(std::uint64_t seed, std::string_view key) {
    std::uint64_t state = seed;
    return splitmix64(state) ^ fnv1a_64(key);
}

std::vector<std::vector<double>> latin_hypercube(std::size_t samples,
                                                 std::span<const std::uint64_t> dim_seeds) {
    if (samples < 1) throw std::invalid_argument("a Latin hypercube needs at least one sample");
    if (samples > k_max_generated)
        throw std::invalid_argument("at most " + std::to_string(k_max_generated) + " samples");
    std::vector<std::vector<double>> out;
    out.reserve(dim_seeds.size());
    for (const std::uint64_t seed : dim_seeds) {
        std::uint64_t state = seed;
        std::vector<std::size_t> perm(samples);
        std::iota(perm.begin(), perm.end(), std::size_t{0});
        for (std::size_t i = samples - 1; i > 0; --i) {
            const auto j = static_cast<std::size_t>(splitmix64(state) % (i + 1));
            std::swap(perm[i], perm[j]);
        }
        std::vector<double> column(samples);
        const double n = static_cast<double>(samples);
        for (std::size_t i = 0; i < samples; ++i)
            column[i] = (static_cast<double>(perm[i]) + uniform01(state)) / n;
        out.push_back(std::move(column));
    }
    return out;
}

std::size_t case_count(const Design& design) {
    if (design.factors.empty()) return 0;
    std::size_t total = 1;
    for (const Factor& f : design.factors) {
        const std::size_t n = f.levels.size();
        if (n == 0) throw std::invalid_argument("factor '" + f.label + "' has no levels");
        if (total > k_max_cases / n)
            throw std::length_error("the sweep has more than " + std::to_string(k_max_cases) +
                                    " cases");
        total *= n;
    }
    return total;
}

std::vector<std::size_t> level_digits(const Design& design, std::size_t index) {
    std::vector<std::size_t> digits(design.factors.size());
    for (std::size_t f = design.factors.size(); f-- > 0;) {
        const std::size_t n = design.factors[f].levels.size();
        digits[f] = index % n;
        index /= n;
    }
    if (index != 0) throw std::out_of_range("case index beyond the design");
    return digits;
}

std::vector<Setting> case_settings(const Design& design, std::size_t index) {
    const std::vector<std::size_t> digits = level_digits(design, index);
    std::vector<Setting> out;
    for (std::size_t f = 0; f < design.factors.size(); ++f) {
        const Level& level = design.factors[f].levels[digits[f]];
        out.insert(out.end(), level.settings.begin(), level.settings.end());
    }
    return out;
}

std::vector<std::vector<Setting>> expand(const Design& design) {
    const std::size_t n = case_count(design);
    std::vector<std::vector<Setting>> out;
    out.reserve(n);
    for (std::size_t i = 0; i < n; ++i) out.push_back(case_settings(design, i));
    return out;
}

const char* to_string(FactorKind kind) {
    switch (kind) {
    case FactorKind::grid:
        return "grid";
    case FactorKind::zip:
        return "zip";
    case FactorKind::list:
        return "list";
    case FactorKind::lhs:
        return "lhs";
    }
    return "grid";
}

} // namespace wakesweep::study
