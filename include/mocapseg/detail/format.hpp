// SPDX-License-Identifier: MIT
#pragma once
// Not API: the one way mocapseg writes numbers as text, independent of iostream state.
#include <charconv>
#include <cstdio>
#include <string>

namespace mocapseg::detail {

/// `value` with `decimals` digits after the point ("%.*f").
inline std::string fixed(double value, int decimals) {
    char buffer[352];   // room for the largest double in %f
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
    return buffer;
}

/// `value` with as few digits as it needs, at most 6 significant ("%g": 50, 0.9, 1e+10), where
/// std::to_string would write 1e-308 as 0.000000.
inline std::string shortest(double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%g", value);
    return buffer;
}

/// `value` exactly as given: the shortest text that reads back as the same double (1000001, 0.1,
/// 1e-300), for messages that quote a value back to its writer.
inline std::string exact(double value) {
    char buffer[32];
    const std::to_chars_result written = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, written.ptr);
}

}  // namespace mocapseg::detail
