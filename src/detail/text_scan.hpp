// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: the small text-scanning pieces the readers share. Everything works on
// std::string_view and std::from_chars (behind a fast path for plain decimals), so scanning neither
// allocates nor depends on the locale.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

namespace mocapseg::text {

inline bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline std::string_view trim(std::string_view s) {
    std::size_t first = 0;
    while (first < s.size() && is_space(s[first])) ++first;
    std::size_t last = s.size();
    while (last > first && is_space(s[last - 1])) --last;
    return s.substr(first, last - first);
}

/// Removes and returns the first whitespace-separated token of `rest`; empty when there is none.
inline std::string_view next_token(std::string_view& rest) {
    std::size_t first = 0;
    while (first < rest.size() && is_space(rest[first])) ++first;
    std::size_t last = first;
    while (last < rest.size() && !is_space(rest[last])) ++last;
    const std::string_view token = rest.substr(first, last - first);
    rest.remove_prefix(last);
    return token;
}

/// The whitespace-separated tokens of `line`, into `tokens` (cleared first).
inline void split_tokens(std::string_view line, std::vector<std::string_view>& tokens) {
    tokens.clear();
    for (std::string_view token = next_token(line); !token.empty(); token = next_token(line)) tokens.push_back(token);
}

inline bool equals_ignoring_case(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i])))
            return false;
    return true;
}

inline bool is_digit(char c) { return c >= '0' && c <= '9'; }

/// Whether the decimal number `token` (which from_chars found out of range) is too small rather
/// than too large: its leading digit's power of ten is negative.
inline bool is_underflow(std::string_view token) {
    std::size_t i = token.empty() || (token[0] != '-' && token[0] != '+') ? 0 : 1;
    long whole_digits = 0;     // significant digits before the decimal point
    long fraction_zeros = 0;   // zeros after it before the first non-zero digit, when there are none
    bool non_zero = false;
    for (; i < token.size() && is_digit(token[i]); ++i)
        if (non_zero || token[i] != '0') non_zero = true, ++whole_digits;
    if (i < token.size() && token[i] == '.') {
        for (++i; i < token.size() && is_digit(token[i]); ++i) {
            if (!non_zero && token[i] == '0') ++fraction_zeros;
            else non_zero = true;
        }
    }
    if (!non_zero) return false;   // zero is never out of range
    long power = whole_digits > 0 ? whole_digits - 1 : -(fraction_zeros + 1);   // of the leading digit
    if (i + 1 < token.size() && (token[i] == 'e' || token[i] == 'E')) {
        const char* first = token.data() + i + 1 + (token[i + 1] == '+' ? 1 : 0);
        long exponent = 0;
        const auto [ptr, ec] = std::from_chars(first, token.data() + token.size(), exponent);
        if (ec == std::errc::result_out_of_range) return *first == '-';
        power += std::clamp(exponent, -1000000L, 1000000L);
    }
    return power < 0;
}

/// Parses a number at the start of [first, last) like std::from_chars (general format), which it
/// calls for anything but plain decimals: those with at most 19 digits, a mantissa below 2^53 and a
/// power of ten up to 22 are one exact multiplication or division away from the correctly rounded
/// result (Clinger's fast path), and nearly every motion-capture value is one of them.
inline std::from_chars_result parse_double(const char* first, const char* last, double& value) {
    // A leading '+' is a valid sign (strtod and every writer's reader take it); from_chars does not
    // take it, so it is stepped over here, but never before another sign ("+-1" stays an error).
    if (last - first > 1 && *first == '+' && first[1] != '-' && first[1] != '+') ++first;
    const char* p = first;
    const bool negative = p < last && *p == '-';
    if (negative) ++p;
    // Digits past the 19th overflow `mantissa`, but such numbers go to from_chars anyway.
    std::uint64_t mantissa = 0;
    int digits = 0;
    for (; p < last && is_digit(*p); ++p, ++digits) mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p - '0');
    int exponent = 0;
    if (p < last && *p == '.') {
        ++p;
        for (; p < last && is_digit(*p); ++p, ++digits, --exponent)
            mantissa = mantissa * 10 + static_cast<std::uint64_t>(*p - '0');
    }
    if (p < last && (*p == 'e' || *p == 'E')) {
        ++p;
        const bool negative_exponent = p < last && *p == '-';
        if (p < last && (*p == '-' || *p == '+')) ++p;
        if (p == last || !is_digit(*p)) digits = 0;  // "1e" and the like: let from_chars decide
        int power = 0;
        for (; p < last && is_digit(*p); ++p) power = std::min(power * 10 + (*p - '0'), 100000);
        exponent += negative_exponent ? -power : power;
    }
    static constexpr double powers_of_ten[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                               1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                               1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
    const bool fast =
        digits > 0 && digits < 20 && mantissa <= (std::uint64_t{1} << 53) && exponent >= -22 && exponent <= 22;
    if (!fast) {
        std::from_chars_result result = std::from_chars(first, last, value);
        // Too small for a double (1e-400): zero with its sign, as strtod gives it, not an error.
        if (result.ec == std::errc::result_out_of_range &&
            is_underflow(std::string_view(first, static_cast<std::size_t>(result.ptr - first)))) {
            value = negative ? -0.0 : 0.0;
            result.ec = std::errc();
        }
        return result;
    }
    const double magnitude = exponent < 0 ? static_cast<double>(mantissa) / powers_of_ten[-exponent]
                                          : static_cast<double>(mantissa) * powers_of_ten[exponent];
    value = negative ? -magnitude : magnitude;
    return {p, std::errc()};
}

/// The whole of `token` as a double (which may be infinite or NaN); nullopt unless all of it is a
/// number. A number too small for a double (1e-400) is zero, with its sign.
inline std::optional<double> to_double(std::string_view token) {
    double value = 0.0;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = parse_double(token.data(), end, value);
    if (ec != std::errc() || ptr != end || token.empty()) return std::nullopt;
    return value;
}

/// The whole of `token` as a finite double; nullopt for anything else, "nan" and "inf" included.
inline std::optional<double> to_finite_double(std::string_view token) {
    const std::optional<double> value = to_double(token);
    if (!value || !std::isfinite(*value)) return std::nullopt;
    return value;
}

/// The whole of `token` as a decimal integer; nullopt unless all of it is one.
inline std::optional<long> to_long(std::string_view token) {
    long value = 0;
    const char* end = token.data() + token.size();
    const auto [ptr, ec] = std::from_chars(token.data(), end, value);
    if (ec != std::errc() || ptr != end || token.empty()) return std::nullopt;
    return value;
}

/// Length of the printable character at the start of `text`: 1 for printable ASCII, 2 to 4 for a
/// well-formed UTF-8 sequence (no overlong forms, surrogates or C1 controls); 0 for anything else.
inline std::size_t printable_length(std::string_view text) {
    const auto byte = [&](std::size_t i) { return i < text.size() ? static_cast<unsigned char>(text[i]) : 0u; };
    const unsigned lead = byte(0);
    if (lead >= 0x20 && lead < 0x7F) return 1;
    const auto continuation = [&](std::size_t i, unsigned low, unsigned high) { return byte(i) >= low && byte(i) <= high; };
    if (lead == 0xC2) return continuation(1, 0xA0, 0xBF) ? 2 : 0;
    if (lead > 0xC2 && lead <= 0xDF) return continuation(1, 0x80, 0xBF) ? 2 : 0;
    if (lead >= 0xE0 && lead <= 0xEF) {
        const unsigned low = lead == 0xE0 ? 0xA0 : 0x80;
        const unsigned high = lead == 0xED ? 0x9F : 0xBF;
        return continuation(1, low, high) && continuation(2, 0x80, 0xBF) ? 3 : 0;
    }
    if (lead >= 0xF0 && lead <= 0xF4) {
        const unsigned low = lead == 0xF0 ? 0x90 : 0x80;
        const unsigned high = lead == 0xF4 ? 0x8F : 0xBF;
        return continuation(1, low, high) && continuation(2, 0x80, 0xBF) && continuation(3, 0x80, 0xBF) ? 4 : 0;
    }
    return 0;
}

/// Characters of the offending text an error message shows at most; a longer one ends in "…".
constexpr std::size_t max_quoted = 80;

/// `text` as an error message shows it: control bytes and bytes that are not UTF-8 written as
/// \xNN, so that a message stays one clean line of text (for a terminal, a log, a JSON string)
/// whatever the input holds, and only its first `limit` characters, so that a 60 MB line makes a
/// short message.
inline std::string shown(std::string_view text, std::size_t limit = max_quoted) {
    std::string out;
    std::size_t count = 0;
    for (std::size_t i = 0; i < text.size(); ++count) {
        if (count == limit) return out + "\u2026";
        if (const std::size_t length = printable_length(text.substr(i))) {
            out.append(text.substr(i, length));
            i += length;
            continue;
        }
        static constexpr char hex[] = "0123456789ABCDEF";
        const auto byte = static_cast<unsigned char>(text[i++]);
        out += {'\\', 'x', hex[byte >> 4], hex[byte & 0xF]};
    }
    return out;
}

/// Characters of a path an error message shows at most; a longer one keeps its start and its end.
constexpr std::size_t max_path_shown = 200;

/// `path` as an error message shows it: as shown(), whole up to max_path_shown characters; a longer
/// one (paths reach 4,096 bytes) as its first 60 and last 140 characters around "…", since the
/// folder it starts with and the file name it ends with are what a reader needs to find it.
inline std::string shown_path(std::string_view path) {
    std::vector<std::size_t> starts;   // where each character begins, as shown() counts them
    for (std::size_t i = 0; i < path.size(); i += std::max<std::size_t>(1, printable_length(path.substr(i)))) starts.push_back(i);
    if (starts.size() <= max_path_shown) return shown(path, path.size());
    // shown() of the first 60 ends in "…"; the tail is shown whole.
    return shown(path, 60) + shown(path.substr(starts[starts.size() - (max_path_shown - 60)]), path.size());
}

/// `text` as an error message shows what it found: shown() in quotes, or "nothing" when empty.
inline std::string in_quotes(std::string_view text) { return text.empty() ? "nothing" : "'" + shown(text) + "'"; }

}  // namespace mocapseg::text
