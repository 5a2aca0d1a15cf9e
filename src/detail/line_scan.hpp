// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: word-at-a-time scanning of text lines for the AMC reader's fast path.
//
// A line of up to 63 bytes is classified into bit masks (bit i for byte i: spaces, digits, '.',
// '-', the line ending) with 16-byte SSE2 compares where available, so its tokens are found without
// walking it byte by byte, and each number is then converted from two 8-byte loads. Nothing here
// depends on the previous number, which lets the processor work on several at once.
//
// Callers guarantee that `padding` readable bytes follow every position they pass in.
#include "detail/text_scan.hpp"

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace mocapseg::line_scan {

/// Readable bytes needed after any position handed to these functions.
constexpr std::size_t padding = 80;   // classify() reads 64 bytes, plain_decimal() 8 from as far as byte 64

/// Index of the lowest set bit of `bits`, which must not be 0.
inline int lowest_bit(std::uint64_t bits) {
#if defined(__GNUC__)
    return __builtin_ctzll(bits);
#else
    int index = 0;
    while (!((bits >> index) & 1)) ++index;
    return index;
#endif
}

/// Eight bytes of text as one number, the first byte lowest.
inline std::uint64_t load_eight(const char* p) {
    std::uint64_t word = 0;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__
    std::memcpy(&word, p, sizeof word);
#else
    for (int i = 7; i >= 0; --i) word = (word << 8) | static_cast<unsigned char>(p[i]);
#endif
    return word;
}

/// The value of the first `count` (0..8) bytes of `word` (see load_eight), which must be ASCII
/// digits, the first one most significant.
inline std::uint64_t digits_value(std::uint64_t word, int count) {
    if (count == 0) return 0;
    // Byte values 0..9 (borrows from the bytes after the digits only reach later bytes), then the
    // digits moved to the top so that the bytes below read as leading zeros.
    std::uint64_t v = (word - 0x3030303030303030) << (8 * (8 - count));
    // Byte i becomes 10 d_i + d_(i+1); the even bytes now hold the four two-digit pairs P0..P3.
    v = v * 10 + (v >> 8);
    // (P0 + P2 2^32)(100 + 10^6 2^32) + (P1 + P3 2^32)(1 + 10^4 2^32) has 10^6 P0 + 10^4 P1 + 100 P2 + P3
    // in its upper 32 bits; the lower 32 bits (100 P0 + P1) cannot carry into them.
    constexpr std::uint64_t pairs_0_2 = 0x000000FF000000FF;
    return ((v & pairs_0_2) * (100 + (std::uint64_t{1000000} << 32)) +
            ((v >> 16) & pairs_0_2) * (1 + (std::uint64_t{10000} << 32))) >>
           32;
}

/// Bit i describes byte i of the (at most 64) bytes at the start of a line.
struct LineMasks {
    std::uint64_t space = 0;     // text::is_space
    std::uint64_t newline = 0;   // '\n'
    std::uint64_t digit = 0;     // '0'..'9'
    std::uint64_t point = 0;     // '.'
    std::uint64_t minus = 0;     // '-'
};

/// The masks of the line at `p`, up to the 16-byte block holding its '\n' (later bits are 0).
inline LineMasks classify(const char* p) {
    LineMasks m;
#if defined(__SSE2__)
    for (int block = 0; block < 4 && m.newline == 0; ++block) {
        const __m128i c = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * block));
        const auto bits = [block](__m128i flags) {
            return static_cast<std::uint64_t>(static_cast<unsigned>(_mm_movemask_epi8(flags))) << (16 * block);
        };
        const auto in_range = [&c](char low, char high) {   // signed compares: bytes >= 0x80 are below 0
            return _mm_and_si128(_mm_cmpgt_epi8(c, _mm_set1_epi8(static_cast<char>(low - 1))),
                                 _mm_cmplt_epi8(c, _mm_set1_epi8(static_cast<char>(high + 1))));
        };
        const __m128i newline = _mm_cmpeq_epi8(c, _mm_set1_epi8('\n'));
        // '\t' '\n' '\v' '\f' '\r' are 9..13; all but the newline are spaces, as is ' '.
        const __m128i space = _mm_or_si128(_mm_cmpeq_epi8(c, _mm_set1_epi8(' ')), _mm_andnot_si128(newline, in_range('\t', '\r')));
        m.space |= bits(space);
        m.newline |= bits(newline);
        m.digit |= bits(in_range('0', '9'));
        m.point |= bits(_mm_cmpeq_epi8(c, _mm_set1_epi8('.')));
        m.minus |= bits(_mm_cmpeq_epi8(c, _mm_set1_epi8('-')));
    }
#else
    for (int i = 0; i < 64 && m.newline == 0; ++i) {
        const std::uint64_t bit = std::uint64_t{1} << i;
        const char c = p[i];
        if (text::is_space(c)) m.space |= bit;
        if (c == '\n') m.newline |= bit;
        if (text::is_digit(c)) m.digit |= bit;
        if (c == '.') m.point |= bit;
        if (c == '-') m.minus |= bit;
    }
#endif
    return m;
}

/// The whitespace-separated tokens of one line of fewer than 64 bytes, as bit masks.
struct LineTokens {
    int length = 0;             // bytes before the '\n'
    std::uint64_t starts = 0;   // first byte of each token
    std::uint64_t ends = 0;     // first byte after each token (a space or the '\n')
};

/// The tokens of the line at the start of `m`; false if its '\n' is not among the 64 bytes.
inline bool tokens_of(const LineMasks& m, LineTokens& tokens) {
    if (m.newline == 0) return false;
    tokens.length = lowest_bit(m.newline);
    const std::uint64_t in_line = (std::uint64_t{1} << tokens.length) - 1;
    const std::uint64_t solid = ~m.space & in_line;
    tokens.starts = solid & ~(solid << 1);
    tokens.ends = (solid << 1) & ~solid;
    return true;
}

/// Where the parts of a plain decimal token lie: an optional '-', at most 7 digits, an optional
/// '.' and at most 7 more digits, at least one digit in all.
struct PlainDecimal {
    int first_digit = 0;      // after the '-', if any
    int point = 0;            // position of the '.', or the token's end when there is none
    int integer_digits = 0;
    int fraction_digits = 0;
    bool negative = false;
};

/// Whether the token [start, end) (of a line classified as `m`, end < 64) is a plain decimal, from
/// the masks alone. Such a token is always a finite number, which text::parse_double reads by its
/// exact fast path; any other token must be given to text::parse_double itself.
inline bool plain_decimal(const LineMasks& m, int start, int end, PlainDecimal& shape) {
    const std::uint64_t token = ((std::uint64_t{1} << end) - 1) & ~((std::uint64_t{1} << start) - 1);
    const std::uint64_t minus = m.minus & token & (std::uint64_t{1} << start);
    const std::uint64_t point = m.point & token;
    if ((point & (point - 1)) != 0 || ((m.digit | point | minus) & token) != token) return false;
    shape.negative = minus != 0;
    shape.first_digit = start + (minus != 0);
    shape.point = point ? lowest_bit(point) : end;
    shape.integer_digits = shape.point - shape.first_digit;
    shape.fraction_digits = point ? end - shape.point - 1 : 0;
    return shape.integer_digits + shape.fraction_digits > 0 && shape.integer_digits <= 7 && shape.fraction_digits <= 7;
}

/// The value of the plain decimal `shape` found at `p`: the same bits as text::parse_double gives.
inline double plain_decimal_value(const char* p, const PlainDecimal& shape) {
    static constexpr std::uint64_t powers_of_ten[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000};
    static constexpr double scale[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7};
    // At most 14 digits: below 2^53, so the mantissa is exact and one division rounds correctly.
    std::uint64_t mantissa = 0;
    const std::uint64_t word = load_eight(p + shape.first_digit);
    const int point_byte = shape.point - shape.first_digit;   // the token's length after the '-' when there is no point
    if (shape.integer_digits + shape.fraction_digits + (shape.fraction_digits > 0) <= 8) {
        // All digits are in `word`: drop the point's byte and read them at once.
        const std::uint64_t below = point_byte < 8 ? word & ((std::uint64_t{1} << (8 * point_byte)) - 1) : word;
        const std::uint64_t above = point_byte < 7 ? (word >> (8 * (point_byte + 1))) << (8 * point_byte) : 0;
        mantissa = digits_value(below | above, shape.integer_digits + shape.fraction_digits);
    } else {
        mantissa = digits_value(word, shape.integer_digits) * powers_of_ten[shape.fraction_digits] +
                   digits_value(load_eight(p + shape.point + 1), shape.fraction_digits);
    }
    // The same operations as parse_double's fast path, so the same bits.
    const double magnitude = shape.fraction_digits > 0 ? static_cast<double>(mantissa) / scale[shape.fraction_digits]
                                                       : static_cast<double>(mantissa) * scale[0];
    return shape.negative ? -magnitude : magnitude;
}

}  // namespace mocapseg::line_scan
