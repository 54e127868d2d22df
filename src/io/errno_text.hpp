#pragma once
// "No space left on device (errno 28, ENOSPC)": an errno for one-line messages (private to io).

#include <fmt/format.h>

#include <cstring>
#include <string>

namespace wakesweep::io::detail {

inline std::string errno_text(int error) {
    const char* name = ::strerrorname_np(error); // glibc >= 2.32; null for an unknown number
    return fmt::format("{} (errno {}{}{})", std::strerror(error), error, name ? ", " : "",
                       name ? name : "");
}

} // namespace wakesweep::io::detail
