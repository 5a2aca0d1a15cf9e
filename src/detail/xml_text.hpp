// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: text inside XML documents (the SVG report and the ELAN export).
#include "detail/text_scan.hpp"

#include <string>
#include <string_view>

namespace mocapseg::xml {

/// `text`, read as UTF-8, with the five XML special characters as entities, safe in element text and
/// in double- or single-quoted attribute values. Control characters, which XML 1.0 cannot carry at
/// all, become '?'; bytes that are not UTF-8 (a Latin-1 file name) and the non-characters U+FFFE and
/// U+FFFF become U+FFFD, as JSON output replaces them, so the document stays well formed.
inline std::string escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (static_cast<unsigned char>(c) >= 0x80) {
            const std::size_t length = text::printable_length(text.substr(i));
            const bool non_character = length == 3 && text.compare(i, 2, "\xEF\xBF") == 0 &&
                                       static_cast<unsigned char>(text[i + 2]) >= 0xBE;
            if (length == 0 || non_character) {
                out += "\xEF\xBF\xBD";
                if (non_character) i += 2;
                continue;
            }
            out.append(text.substr(i, length));
            i += length - 1;
            continue;
        }
        switch (c) {
            case '&': out += "&amp;"; break;
            case '<': out += "&lt;"; break;
            case '>': out += "&gt;"; break;
            case '"': out += "&quot;"; break;
            case '\'': out += "&apos;"; break;
            default: out += (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n' && c != '\r') ? '?' : c;
        }
    }
    return out;
}

}  // namespace mocapseg::xml
