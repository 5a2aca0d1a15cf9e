// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: text inside XML documents (the SVG report and the ELAN export).
#include <string>
#include <string_view>

namespace mocapseg::xml {

/// `text` with the five XML special characters as entities, safe in element text and in
/// double- or single-quoted attribute values. Control characters, which XML 1.0 cannot carry at
/// all, become '?'.
inline std::string escape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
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
