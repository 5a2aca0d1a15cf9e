// SPDX-License-Identifier: MIT
#include "mocapseg/io/behaviour_names.hpp"

#include "mocapseg/error.hpp"
#include "base/line_reader.hpp"
#include "detail/text_scan.hpp"

#include <cctype>
#include <charconv>
#include <string_view>

namespace mocapseg {
namespace {

constexpr long kMaxId = 1000000;   // far above any recording's behaviours; bounds the table

std::string_view trimmed(std::string_view text) {
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.remove_prefix(1);
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.remove_suffix(1);
    return text;
}

}  // namespace

std::vector<std::string> read_behaviour_names(const std::string& path) {
    base::LineReader lines(path, "behaviour names file");
    std::vector<std::string> names;
    std::string_view line;
    while (lines.next(line)) {
        const std::string_view text = trimmed(line);
        if (text.empty() || text.front() == '#') continue;
        const auto fail = [&](const std::string& message) { throw Error(path, lines.line_number(), message); };
        std::string_view id_text = text.substr(0, text.find_first_of(" \t"));
        const std::string_view name = trimmed(text.substr(id_text.size()));
        if (!id_text.empty() && (id_text.front() == 'B' || id_text.front() == 'b')) id_text.remove_prefix(1);
        long id = -1;
        const auto [end, error] = std::from_chars(id_text.data(), id_text.data() + id_text.size(), id);
        if (id_text.empty() || error != std::errc() || end != id_text.data() + id_text.size() || id < 0)
            fail("expected 'B<id> name' (e.g. 'B0 walk'), found " + text::in_quotes(text));
        if (id > kMaxId) fail("expected a behaviour id of at most " + std::to_string(kMaxId) + ", found " + std::to_string(id));
        if (name.empty()) fail("expected a name after B" + std::to_string(id) + ", found none");
        // Names go into XML (EAF, SVG), tab-separated labels and terminals: UTF-8 text without control
        // characters is what every one of them holds as it is.
        for (std::size_t i = 0; i < name.size();) {
            const std::size_t length = text::printable_length(name.substr(i));
            if (length == 0)
                fail("expected a name of printable UTF-8 text, found " + text::in_quotes(name.substr(i, 1)) + " in " +
                     text::in_quotes(name));
            i += length;
        }
        if (static_cast<std::size_t>(id) >= names.size()) names.resize(static_cast<std::size_t>(id) + 1);
        if (!names[static_cast<std::size_t>(id)].empty())
            fail("B" + std::to_string(id) + " is named twice (" + text::in_quotes(names[static_cast<std::size_t>(id)]) +
                 " and " + text::in_quotes(name) + ")");
        names[static_cast<std::size_t>(id)] = std::string(name);
    }
    return names;
}

}  // namespace mocapseg
