// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: mathematical constants (C++17 has no std::numbers).

namespace mocapseg::detail {

constexpr double pi = 3.14159265358979323846;

}  // namespace mocapseg::detail
