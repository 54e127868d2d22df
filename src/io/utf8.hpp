#pragma once
// UTF-8 validation (private to io): the texts that go into attributes declared UTF-8, and the
// input files, are checked with it.

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace wakesweep::io::detail {

// Offset of the first byte that is not part of valid UTF-8 (overlong forms, surrogates and
// code points past U+10FFFF are invalid), or of the first NUL when `nul_ok` is false;
// std::string_view::npos when there is none.
inline std::size_t first_bad_utf8(std::string_view text, bool nul_ok = false) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(text.data());
    const std::size_t n = text.size();
    for (std::size_t i = 0; i < n;) {
        const unsigned char c = bytes[i];
        if (c < 0x80) {
            if (c == 0 && !nul_ok) return i;
            ++i;
            continue;
        }
        std::size_t length = 0;
        std::uint32_t code = 0;
        if ((c & 0xE0) == 0xC0)
            length = 2, code = c & 0x1Fu;
        else if ((c & 0xF0) == 0xE0)
            length = 3, code = c & 0x0Fu;
        else if ((c & 0xF8) == 0xF0)
            length = 4, code = c & 0x07u;
        bool valid = length != 0 && i + length <= n;
        for (std::size_t k = 1; valid && k < length; ++k) {
            valid = (bytes[i + k] & 0xC0) == 0x80;
            code = (code << 6) | (bytes[i + k] & 0x3Fu);
        }
        static constexpr std::uint32_t k_least[5] = {0, 0, 0x80, 0x800, 0x10000};
        valid = valid && code >= k_least[length] && code <= 0x10FFFF &&
                !(code >= 0xD800 && code <= 0xDFFF);
        if (!valid) return i;
        i += length;
    }
    return std::string_view::npos;
}

} // namespace wakesweep::io::detail
