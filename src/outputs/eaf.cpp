// SPDX-License-Identifier: MIT
#include "mocapseg/outputs/formats.hpp"

#include "detail/paths.hpp"
#include "detail/xml_text.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mocapseg {
namespace {

long long milliseconds(double seconds) { return std::llround(seconds * 1000.0); }

std::string utc_now() {
    const std::time_t now = std::time(nullptr);
    std::tm utc{};
    ::gmtime_r(&now, &utc);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &utc);
    return buffer;
}

// A file: URL of `path` made absolute, with every byte outside the unreserved set percent-encoded.
std::string file_url(const std::string& path) {
    std::error_code ec;
    std::filesystem::path absolute = std::filesystem::absolute(path, ec);
    if (ec) absolute = path;
    std::string url = "file://";
    for (const char c : absolute.lexically_normal().generic_string()) {
        const auto byte = static_cast<unsigned char>(c);
        if (std::isalnum(byte) || c == '/' || c == '-' || c == '.' || c == '_' || c == '~') {
            url += c;
        } else {
            char escaped[4];
            std::snprintf(escaped, sizeof escaped, "%%%02X", byte);
            url += escaped;
        }
    }
    return url;
}

// ELAN only plays media whose MIME type it knows; motion files are linked as "unknown".
std::string mime_type(const std::string& path) {
    const std::string extension = detail::lowercase_extension(path);
    static const std::map<std::string, std::string> known = {
        {".mp4", "video/mp4"}, {".mpg", "video/mpeg"},     {".mpeg", "video/mpeg"},
        {".mov", "video/quicktime"}, {".wav", "audio/x-wav"}, {".xml", "text/xml"}};
    const auto found = known.find(extension);
    return found == known.end() ? "unknown" : found->second;
}

}  // namespace

std::string to_eaf(const Segmentation& r, const std::string& media, const std::string& date) {
    // Adjacent segments share a boundary, so time slots are numbered by distinct time.
    std::map<long long, std::size_t> slots;
    for (const Segment& s : r.segments) {
        slots.emplace(milliseconds(s.start_s), 0);
        slots.emplace(milliseconds(s.end_s), 0);
    }
    std::size_t next_slot = 1;
    for (auto& slot : slots) slot.second = next_slot++;

    std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    out += "<ANNOTATION_DOCUMENT AUTHOR=\"mocapseg\" DATE=\"" + xml::escape(date.empty() ? utc_now() : date) +
           "\" FORMAT=\"3.0\" VERSION=\"3.0\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
           "xsi:noNamespaceSchemaLocation=\"http://www.mpi.nl/tools/elan/EAFv3.0.xsd\">\n";
    out += "    <HEADER MEDIA_FILE=\"\" TIME_UNITS=\"milliseconds\">\n";
    if (!media.empty())
        out += "        <MEDIA_DESCRIPTOR MEDIA_URL=\"" + xml::escape(file_url(media)) + "\" MIME_TYPE=\"" +
               mime_type(media) + "\" RELATIVE_MEDIA_URL=\"./" +
               xml::escape(std::filesystem::path(media).filename().string()) + "\"/>\n";
    out += "        <PROPERTY NAME=\"lastUsedAnnotationId\">" + std::to_string(2 * r.segments.size()) + "</PROPERTY>\n";
    out += "    </HEADER>\n    <TIME_ORDER>\n";
    for (const auto& [ms, id] : slots)
        out += "        <TIME_SLOT TIME_SLOT_ID=\"ts" + std::to_string(id) + "\" TIME_VALUE=\"" + std::to_string(ms) + "\"/>\n";
    out += "    </TIME_ORDER>\n";
    // Two tiers over the same time slots: the segments in order, and what each one is (its
    // behaviour), so that ELAN can search and colour "every B3" across the take.
    std::size_t annotation = 0;
    const auto tier = [&](const char* id, const char* type, auto&& value) {
        out += std::string("    <TIER LINGUISTIC_TYPE_REF=\"") + type + "\" TIER_ID=\"" + id + "\">\n";
        for (std::size_t i = 0; i < r.segments.size(); ++i) {
            const Segment& s = r.segments[i];
            out += "        <ANNOTATION>\n            <ALIGNABLE_ANNOTATION ANNOTATION_ID=\"a" + std::to_string(++annotation) +
                   "\" TIME_SLOT_REF1=\"ts" + std::to_string(slots.at(milliseconds(s.start_s))) + "\" TIME_SLOT_REF2=\"ts" +
                   std::to_string(slots.at(milliseconds(s.end_s))) + "\">\n                <ANNOTATION_VALUE>" +
                   xml::escape(value(i, s)) + "</ANNOTATION_VALUE>\n            </ALIGNABLE_ANNOTATION>\n        </ANNOTATION>\n";
        }
        out += "    </TIER>\n";
    };
    tier("segments", "segment", [](std::size_t i, const Segment&) { return "segment " + std::to_string(i + 1); });
    tier("behaviours", "behaviour", [&](std::size_t, const Segment& s) { return segment_name(r, s); });
    // The behaviours' names as a controlled vocabulary, so ELAN offers them when an annotation of
    // that tier is edited; each once, in order of first appearance.
    out += "    <LINGUISTIC_TYPE GRAPHIC_REFERENCES=\"false\" LINGUISTIC_TYPE_ID=\"segment\" TIME_ALIGNABLE=\"true\"/>\n";
    out += "    <LINGUISTIC_TYPE CONTROLLED_VOCABULARY_REF=\"mocapseg-behaviours\" GRAPHIC_REFERENCES=\"false\" "
           "LINGUISTIC_TYPE_ID=\"behaviour\" TIME_ALIGNABLE=\"true\"/>\n";
    out += "    <LANGUAGE LANG_DEF=\"http://cdb.iso.org/lg/CDB-00130975-001\" LANG_ID=\"und\" LANG_LABEL=\"undetermined (und)\"/>\n";
    out += "    <CONTROLLED_VOCABULARY CV_ID=\"mocapseg-behaviours\">\n"
           "        <DESCRIPTION LANG_REF=\"und\">mocapseg behaviours: equal names, the same kind of motion</DESCRIPTION>\n";
    std::vector<std::string> names;
    for (const Segment& s : r.segments)
        if (std::find(names.begin(), names.end(), segment_name(r, s)) == names.end()) names.push_back(segment_name(r, s));
    for (std::size_t n = 0; n < names.size(); ++n)
        out += "        <CV_ENTRY_ML CVE_ID=\"cve" + std::to_string(n + 1) + "\">\n            <CVE_VALUE LANG_REF=\"und\">" +
               xml::escape(names[n]) + "</CVE_VALUE>\n        </CV_ENTRY_ML>\n";
    out += "    </CONTROLLED_VOCABULARY>\n";
    out += "</ANNOTATION_DOCUMENT>\n";
    return out;
}

}  // namespace mocapseg
