// SPDX-License-Identifier: MIT
#pragma once
// Checks of option values that CLI11's own conversions let through: NaN passes a CLI::Range (every
// comparison with NaN is false), and an unsigned integer takes -1 as 2^64-1 and clamps 2^64.
//
//   app.add_option("--tolerance", seconds)->check(cli::a_number)->check(CLI::Range(0.0, 3600.0));
//   app.add_option("--seed", seed)->check(cli::whole_number<std::uint64_t>());
#include <CLI/CLI.hpp>

#include <charconv>
#include <cstdlib>
#include <limits>
#include <string>

namespace cli {

/// Refuses NaN (which CLI::Range accepts); anything else is left to the option's conversion.
inline const CLI::Validator a_number(
    [](std::string& text) -> std::string {
        const double value = std::strtod(text.c_str(), nullptr);
        return value != value ? "expected a number, found " + text : "";
    },
    "", "a_number");

/// Refuses anything but a whole decimal number that a T holds exactly: "-1" for an unsigned T,
/// 2^64 for a 64-bit one, "1.5".
template <class T>
CLI::Validator whole_number() {
    return CLI::Validator(
        [](std::string& text) -> std::string {
            T value{};
            const char* end = text.data() + text.size();
            const auto [stop, error] = std::from_chars(text.data(), end, value);
            if (error == std::errc() && stop == end) return "";
            return "expected a whole number from " + std::to_string(std::numeric_limits<T>::min()) + " to " +
                   std::to_string(std::numeric_limits<T>::max()) + ", found " + text;
        },
        "", "whole_number");
}

}  // namespace cli
