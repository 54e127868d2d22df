#include "wakesweep/study/case_id.hpp"

#include <algorithm>

namespace wakesweep::study {

std::uint64_t fnv1a_64(std::string_view text) {
    std::uint64_t hash = 0xcbf29ce484222325ULL;
    for (const char c : text) {
        hash ^= static_cast<unsigned char>(c);
        hash *= 0x100000001b3ULL;
    }
    return hash;
}

std::string hex64(std::uint64_t value) {
    static constexpr char k_digits[] = "0123456789abcdef";
    std::string out(16, '0');
    for (int i = 15; i >= 0; --i) {
        out[static_cast<std::size_t>(i)] = k_digits[value & 0xfU];
        value >>= 4;
    }
    return out;
}

bool is_identity_key(std::string_view key) {
    return !(key.starts_with("output.") || key == "solver.threads");
}

std::string canonical_text(const Parameters& parameters) {
    std::vector<const std::pair<std::string, std::string>*> kept;
    kept.reserve(parameters.size());
    for (const auto& p : parameters)
        if (is_identity_key(p.first)) kept.push_back(&p);
    std::sort(kept.begin(), kept.end(),
              [](const auto* a, const auto* b) { return a->first < b->first; });
    std::string out(k_case_hash_version);
    out += '\n';
    for (const auto* p : kept) out.append(p->first).append("=").append(p->second).append("\n");
    return out;
}

std::string case_hash(const Parameters& parameters) {
    return hex64(fnv1a_64(canonical_text(parameters)));
}

} // namespace wakesweep::study
