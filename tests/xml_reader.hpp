// SPDX-License-Identifier: MIT
#pragma once
// A small, strict XML reader for the tests of the SVG and EAF outputs: it checks well-formedness
// (one root, balanced and properly nested tags, quoted attributes without '<', no duplicate
// attributes, only known entities) and returns the elements with their decoded attributes and text.
#include <cstddef>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace xml_reader {

struct Element {
    std::string name;
    std::map<std::string, std::string> attributes;  // entities decoded
    std::string text;                                // decoded character data directly inside
    std::size_t parent = 0;                          // index; the root is its own parent
    std::vector<std::size_t> children;               // indices, in document order

    std::string attribute(const std::string& key) const {
        const auto found = attributes.find(key);
        if (found == attributes.end()) throw std::runtime_error("element <" + name + "> has no attribute " + key);
        return found->second;
    }
    bool has_class(const std::string& token) const {
        const auto found = attributes.find("class");
        if (found == attributes.end()) return false;
        const std::string& classes = found->second;
        for (std::size_t start = 0; start <= classes.size();) {
            std::size_t end = classes.find(' ', start);
            if (end == std::string::npos) end = classes.size();
            if (classes.compare(start, end - start, token) == 0 && end - start == token.size()) return true;
            start = end + 1;
        }
        return false;
    }
};

struct Document {
    std::vector<Element> elements;  // elements[0] is the root; document order

    const Element& root() const { return elements.front(); }
    std::vector<const Element*> named(const std::string& name) const {
        std::vector<const Element*> found;
        for (const Element& e : elements)
            if (e.name == name) found.push_back(&e);
        return found;
    }
    std::vector<const Element*> with_classes(const std::string& name, const std::vector<std::string>& classes) const {
        std::vector<const Element*> found;
        for (const Element& e : elements) {
            bool all = e.name == name;
            for (const std::string& c : classes) all = all && e.has_class(c);
            if (all) found.push_back(&e);
        }
        return found;
    }
};

namespace detail {

class Parser {
public:
    explicit Parser(const std::string& text) : s_(text) {}

    Document parse() {
        skip_misc();
        if (!at("<")) fail("expected the root element");
        std::vector<std::size_t> open;
        while (true) {
            if (open.empty() && !doc_.elements.empty()) break;
            if (pos_ >= s_.size()) fail("end of document inside <" + doc_.elements[open.back()].name + ">");
            if (at("<!--")) {
                skip_past("-->");
            } else if (at("<?")) {
                skip_past("?>");
            } else if (at("<![CDATA[")) {
                const std::size_t end = s_.find("]]>", pos_);
                if (end == std::string::npos || open.empty()) fail("bad CDATA section");
                doc_.elements[open.back()].text += s_.substr(pos_ + 9, end - pos_ - 9);
                pos_ = end + 3;
            } else if (at("</")) {
                pos_ += 2;
                const std::string name = read_name();
                skip_space();
                expect(">");
                if (open.empty() || doc_.elements[open.back()].name != name) fail("unbalanced closing tag </" + name + ">");
                open.pop_back();
            } else if (at("<")) {
                ++pos_;
                Element e;
                e.name = read_name();
                e.parent = open.empty() ? 0 : open.back();
                bool empty = false;
                while (true) {
                    const bool spaced = skip_space();
                    if (at("/>")) {
                        pos_ += 2;
                        empty = true;
                        break;
                    }
                    if (at(">")) {
                        ++pos_;
                        break;
                    }
                    if (!spaced) fail("expected a space before an attribute");
                    const std::string key = read_name();
                    skip_space();
                    expect("=");
                    skip_space();
                    if (pos_ >= s_.size() || (s_[pos_] != '"' && s_[pos_] != '\'')) fail("unquoted attribute " + key);
                    const char quote = s_[pos_++];
                    const std::size_t end = s_.find(quote, pos_);
                    if (end == std::string::npos) fail("unterminated attribute " + key);
                    const std::string raw = s_.substr(pos_, end - pos_);
                    if (raw.find('<') != std::string::npos) fail("'<' in attribute " + key);
                    if (!e.attributes.emplace(key, decode(raw)).second) fail("duplicate attribute " + key);
                    pos_ = end + 1;
                }
                const std::size_t index = doc_.elements.size();
                if (!open.empty()) doc_.elements[open.back()].children.push_back(index);
                doc_.elements.push_back(std::move(e));
                if (!empty) open.push_back(index);
            } else {
                const std::size_t end = s_.find('<', pos_);
                const std::string raw = s_.substr(pos_, end == std::string::npos ? std::string::npos : end - pos_);
                if (open.empty()) fail("text outside the root element");
                if (raw.find("]]>") != std::string::npos) fail("']]>' in text");
                doc_.elements[open.back()].text += decode(raw);
                pos_ = end == std::string::npos ? s_.size() : end;
            }
        }
        skip_misc();
        if (pos_ != s_.size()) fail("content after the root element");
        return std::move(doc_);
    }

private:
    [[noreturn]] void fail(const std::string& message) const {
        throw std::runtime_error("malformed XML at offset " + std::to_string(pos_) + ": " + message);
    }
    bool at(const char* token) const { return s_.compare(pos_, std::char_traits<char>::length(token), token) == 0; }
    void expect(const char* token) {
        if (!at(token)) fail(std::string("expected '") + token + "'");
        pos_ += std::char_traits<char>::length(token);
    }
    void skip_past(const char* token) {
        const std::size_t end = s_.find(token, pos_);
        if (end == std::string::npos) fail(std::string("missing '") + token + "'");
        pos_ = end + std::char_traits<char>::length(token);
    }
    bool skip_space() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r')) ++pos_;
        return pos_ > start;
    }
    void skip_misc() {
        while (true) {
            skip_space();
            if (at("<?")) skip_past("?>");
            else if (at("<!--")) skip_past("-->");
            else if (at("<!DOCTYPE")) skip_past(">");
            else return;
        }
    }
    static bool name_char(char c, bool first) {
        const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == ':';
        return letter || (!first && ((c >= '0' && c <= '9') || c == '-' || c == '.'));
    }
    std::string read_name() {
        const std::size_t start = pos_;
        while (pos_ < s_.size() && name_char(s_[pos_], pos_ == start)) ++pos_;
        if (pos_ == start) fail("expected a name");
        return s_.substr(start, pos_ - start);
    }
    std::string decode(const std::string& raw) const {
        static const std::map<std::string, std::string> entities = {
            {"amp", "&"}, {"lt", "<"}, {"gt", ">"}, {"quot", "\""}, {"apos", "'"}};
        std::string out;
        for (std::size_t i = 0; i < raw.size(); ++i) {
            if (raw[i] != '&') {
                out += raw[i];
                continue;
            }
            const std::size_t end = raw.find(';', i);
            if (end == std::string::npos) fail("'&' without ';'");
            const std::string name = raw.substr(i + 1, end - i - 1);
            const auto found = entities.find(name);
            if (found != entities.end()) {
                out += found->second;
            } else if (name.size() > 1 && name[0] == '#') {
                const long code = name[1] == 'x' ? std::stol(name.substr(2), nullptr, 16) : std::stol(name.substr(1));
                if (code < 0x20 || code > 0x7e) fail("character reference outside ASCII in a test document");
                out += static_cast<char>(code);
            } else {
                fail("unknown entity &" + name + ";");
            }
            i = end;
        }
        return out;
    }

    const std::string& s_;
    std::size_t pos_ = 0;
    Document doc_;
};

}  // namespace detail

/// Parses `text`; throws std::runtime_error naming the offset of the first error.
inline Document parse(const std::string& text) { return detail::Parser(text).parse(); }

}  // namespace xml_reader
