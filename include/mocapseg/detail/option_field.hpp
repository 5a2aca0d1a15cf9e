// SPDX-License-Identifier: MIT
#pragma once
// Not API: how a stage's options describe themselves. Each stage's option struct lists its fields
// once, in a static `fields(self, visit)` that calls `visit(member, OptionField{...})` per field;
// validation, the JSON "parameters", the SVG subtitle, the command-line flags and their --help
// defaults are all made from that one list (see pipeline/options.hpp).
#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"

#include <cmath>
#include <string>
#include <type_traits>

namespace mocapseg {

/// A pipeline setting: its key (JSON "parameters", SVG subtitle), command-line flag (without "--"),
/// meaning, and the values that work.
struct OptionField {
    const char* key;              // "median_window"
    const char* flag;             // "median-window"
    const char* help;             // for --help
    const char* name;             // in messages: "median window"
    const char* rule = "";        // in messages: "odd, from 3 to 10001"
    double min = 0;               // inclusive, unless min_exclusive
    double max = 0;               // inclusive
    bool min_exclusive = false;
    bool odd = false;
    bool checked = true;          // false: every value works (e.g. a seed)
};

namespace detail {

template <class T>
std::string option_value_text(T value) {
    if constexpr (std::is_floating_point_v<T>) return exact(static_cast<double>(value));
    else return std::to_string(value);
}

/// Throws OptionError unless `value` is one that `field` allows.
template <class T>
void check_option(const OptionField& field, T value) {
    if (!field.checked) return;
    const auto v = static_cast<double>(value);
    const bool above_min = field.min_exclusive ? v > field.min : v >= field.min;
    if (above_min && v <= field.max && (!field.odd || std::fmod(v, 2.0) == 1.0)) return;
    throw OptionError("invalid option '" + std::string(field.key) + "' (" + field.name + "): must be " + field.rule +
                      ", got " + option_value_text(value));
}

}  // namespace detail

/// Throws OptionError naming the first field of `options` (any struct with a static fields()) that
/// cannot work.
template <class Options>
void check_fields(const Options& options) {
    Options::fields(options, [](const auto& value, const OptionField& field) { detail::check_option(field, value); });
}

}  // namespace mocapseg
