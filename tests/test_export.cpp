// SPDX-License-Identifier: MIT
// Exports for other tools: the ELAN document (structure, ascending time slots, one annotation per
// segment at the segment's times), the Audacity label track, the CSV kept as it was, the atomic
// writers, and the CLI formats eaf and labels.
#include "cli_run.hpp"
#include "test_support.hpp"
#include "xml_reader.hpp"
#include "detail/text_scan.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/base/atomic_file.hpp>
#include <mocapseg/outputs/formats.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <fstream>
#include <map>
#include <set>

namespace {

namespace fs = std::filesystem;
using xml_reader::Document;
using xml_reader::Element;

mocapseg::Segment segment(long start, long end, double fps, int cluster) {
    mocapseg::Segment s;
    s.start_frame = start;
    s.end_frame = end;
    s.start_s = static_cast<double>(start - 1) / fps;
    s.end_s = static_cast<double>(end) / fps;
    s.cluster = cluster;
    return s;
}

// 1501 frames at 120 fps in three segments; the last ends at 1501 / 120 = 12.508333 s.
mocapseg::Segmentation three_segments() {
    mocapseg::Segmentation r;
    r.frames = 1501;
    r.fps = 120.0;
    r.segments = {segment(1, 600, 120.0, 0), segment(601, 1200, 120.0, 2), segment(1201, 1501, 120.0, 1)};
    r.cuts = {{601, 5.0}, {1201, 10.0}};
    return r;
}

std::vector<std::string> child_names(const Document& d, const Element& e) {
    std::vector<std::string> names;
    for (const std::size_t c : e.children) names.push_back(d.elements[c].name);
    return names;
}

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (std::size_t at; (at = text.find(separator, start)) != std::string::npos; start = at + 1)
        parts.push_back(text.substr(start, at - start));
    parts.push_back(text.substr(start));
    return parts;
}

// `text` matches `pattern`, where '9' stands for any digit and every other character for itself.
bool matches(const std::string& text, const std::string& pattern) {
    if (text.size() != pattern.size()) return false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const bool digit = text[i] >= '0' && text[i] <= '9';
        if (pattern[i] == '9' ? !digit : text[i] != pattern[i]) return false;
    }
    return true;
}

// Seconds with exactly six decimals, e.g. "12.508333".
bool six_decimals(const std::string& text) {
    const std::size_t point = text.find('.');
    return point != std::string::npos && point > 0 && matches(text, std::string(point, '9') + "." + std::string(6, '9'));
}

std::set<std::string> folder_listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
    return names;
}

}  // namespace

TEST_CASE("EAF document: ELAN 3.0 structure linked to the media file") {
    const Document d = xml_reader::parse(mocapseg::to_eaf(three_segments(), "/data/take one&two.mp4", "2024-01-02T03:04:05Z"));
    const Element& root = d.root();
    REQUIRE(root.name == "ANNOTATION_DOCUMENT");
    CHECK(root.attribute("FORMAT") == "3.0");
    CHECK(root.attribute("VERSION") == "3.0");
    CHECK(root.attribute("DATE") == "2024-01-02T03:04:05Z");
    CHECK(root.attribute("AUTHOR") == "mocapseg");
    CHECK(root.attribute("xsi:noNamespaceSchemaLocation") == "http://www.mpi.nl/tools/elan/EAFv3.0.xsd");
    // The schema's order of the top-level elements.
    CHECK(child_names(d, root) == std::vector<std::string>{"HEADER", "TIME_ORDER", "TIER", "TIER", "LINGUISTIC_TYPE",
                                                            "LINGUISTIC_TYPE", "LANGUAGE", "CONTROLLED_VOCABULARY"});

    const Element& header = *d.named("HEADER").at(0);
    CHECK(header.attribute("TIME_UNITS") == "milliseconds");
    const Element& media = *d.named("MEDIA_DESCRIPTOR").at(0);
    CHECK(media.parent == static_cast<std::size_t>(&header - d.elements.data()));
    CHECK(media.attribute("MEDIA_URL") == "file:///data/take%20one%26two.mp4");
    CHECK(media.attribute("MIME_TYPE") == "video/mp4");
    CHECK(media.attribute("RELATIVE_MEDIA_URL") == "./take one&two.mp4");

    // A tier of the segments and a tier of their behaviours, each with its own type.
    const Element& segments = *d.named("TIER").at(0);
    CHECK(segments.attribute("TIER_ID") == "segments");
    CHECK(segments.attribute("LINGUISTIC_TYPE_REF") == "segment");
    const Element& behaviours = *d.named("TIER").at(1);
    CHECK(behaviours.attribute("TIER_ID") == "behaviours");
    CHECK(behaviours.attribute("LINGUISTIC_TYPE_REF") == "behaviour");
    const Element& segment_type = *d.named("LINGUISTIC_TYPE").at(0);
    CHECK(segment_type.attribute("LINGUISTIC_TYPE_ID") == "segment");
    CHECK(segment_type.attributes.count("CONTROLLED_VOCABULARY_REF") == 0);
    const Element& type = *d.named("LINGUISTIC_TYPE").at(1);
    CHECK(type.attribute("LINGUISTIC_TYPE_ID") == "behaviour");
    CHECK(type.attribute("TIME_ALIGNABLE") == "true");
    // The annotations' names (three_segments() has no behaviours: cluster 0, 2, 1) as the vocabulary,
    // each once, in order of first appearance.
    CHECK(type.attribute("CONTROLLED_VOCABULARY_REF") == "mocapseg-behaviours");
    CHECK(d.named("CONTROLLED_VOCABULARY").at(0)->attribute("CV_ID") == "mocapseg-behaviours");
    std::vector<std::string> entries;
    for (const Element* value : d.named("CVE_VALUE")) {
        CHECK(value->attribute("LANG_REF") == d.named("LANGUAGE").at(0)->attribute("LANG_ID"));
        entries.push_back(value->text);
    }
    CHECK(entries == std::vector<std::string>{"cluster 0", "cluster 2", "cluster 1"});
}

TEST_CASE("EAF of a media path and behaviour names that are not UTF-8 is UTF-8 XML") {
    mocapseg::Segmentation s = three_segments();
    s.behaviour_names = {"B0 \xc4" "bung"};   // what an unchecked Latin-1 names file would give
    for (mocapseg::Segment& g : s.segments) g.behaviour = 0;
    const std::string eaf = mocapseg::to_eaf(s, "/data/\xc4" "bung\x01.mp4", "2024-01-02T03:04:05Z");
    for (std::size_t i = 0; i < eaf.size();) {   // every byte belongs to a well-formed UTF-8 character
        const std::size_t length = static_cast<unsigned char>(eaf[i]) < 0x80 ? 1 : mocapseg::text::printable_length(
                                                                                      std::string_view(eaf).substr(i));
        REQUIRE(length > 0);
        i += length;
    }
    const Document d = xml_reader::parse(eaf);
    CHECK(d.named("MEDIA_DESCRIPTOR").at(0)->attribute("MEDIA_URL").find("%C4bung") != std::string::npos);
    CHECK(d.named("CVE_VALUE").at(0)->text == "B0 \xef\xbf\xbd" "bung");
}

TEST_CASE("EAF without media links nothing") {
    const Document d = xml_reader::parse(mocapseg::to_eaf(three_segments(), "", "2024-01-02T03:04:05Z"));
    CHECK(d.named("MEDIA_DESCRIPTOR").empty());
    CHECK(d.named("ALIGNABLE_ANNOTATION").size() == 6);
}

TEST_CASE("EAF time slots ascend and each segment is one annotation at its times") {
    const mocapseg::Segmentation r = three_segments();
    const Document d = xml_reader::parse(mocapseg::to_eaf(r, "take.amc", "2024-01-02T03:04:05Z"));
    std::map<std::string, long> slot_ms;
    long previous = -1;
    for (const Element* slot : d.named("TIME_SLOT")) {
        const long ms = std::stol(slot->attribute("TIME_VALUE"));
        CHECK(ms > previous);
        previous = ms;
        CHECK(slot_ms.emplace(slot->attribute("TIME_SLOT_ID"), ms).second);   // ids are unique
    }
    // Adjacent segments share their boundary: 0, 5000, 10000 and 12508 (12.508333 s rounded).
    CHECK(slot_ms.size() == 4);
    CHECK(previous == 12508);

    const std::vector<const Element*> annotations = d.named("ALIGNABLE_ANNOTATION");
    REQUIRE(annotations.size() == 6);   // the segments tier, then the behaviours tier
    const long expected[3][2] = {{0, 5000}, {5000, 10000}, {10000, 12508}};
    const char* const values[6] = {"segment 1", "segment 2", "segment 3", "cluster 0", "cluster 2", "cluster 1"};
    std::set<std::string> ids;
    for (std::size_t i = 0; i < 6; ++i) {
        const Element& a = *annotations[i];
        CHECK(d.elements[a.parent].name == "ANNOTATION");
        CHECK(ids.insert(a.attribute("ANNOTATION_ID")).second);
        CHECK(slot_ms.at(a.attribute("TIME_SLOT_REF1")) == expected[i % 3][0]);
        CHECK(slot_ms.at(a.attribute("TIME_SLOT_REF2")) == expected[i % 3][1]);
        REQUIRE(a.children.size() == 1);
        CHECK(d.elements[a.children[0]].name == "ANNOTATION_VALUE");
        CHECK(d.elements[a.children[0]].text == values[i]);
    }
    // A motion file is linked with the type ELAN uses for media it cannot play.
    CHECK(d.named("MEDIA_DESCRIPTOR").at(0)->attribute("MIME_TYPE") == "unknown");
}

TEST_CASE("EAF date defaults to the current UTC time") {
    const Document d = xml_reader::parse(mocapseg::to_eaf(three_segments(), "take.amc"));
    CHECK(matches(d.root().attribute("DATE"), "9999-99-99T99:99:99Z"));
}

TEST_CASE("Audacity labels: start, end and label per segment, six decimals") {
    const mocapseg::Segmentation r = three_segments();
    const std::string labels = mocapseg::to_labels(r);
    std::vector<std::string> lines = split(labels, '\n');
    REQUIRE(lines.back().empty());   // every line ends with a newline
    lines.pop_back();
    REQUIRE(lines.size() == r.segments.size());
    for (std::size_t i = 0; i < lines.size(); ++i) {
        const std::vector<std::string> fields = split(lines[i], '\t');
        REQUIRE(fields.size() == 3);
        CHECK(six_decimals(fields[0]));
        CHECK(six_decimals(fields[1]));
        CHECK(std::stod(fields[0]) == Approx(r.segments[i].start_s).margin(5e-7));
        CHECK(std::stod(fields[1]) == Approx(r.segments[i].end_s).margin(5e-7));
        CHECK(fields[2] == "cluster " + std::to_string(r.segments[i].cluster));
    }
    CHECK(lines[2] == "10.000000\t12.508333\tcluster 1");
}

TEST_CASE("CSV: start_frame,end_frame,start_s,end_s,cluster,behaviour (-1: none)") {
    CHECK(mocapseg::to_csv(three_segments()) ==
          "start_frame,end_frame,start_s,end_s,cluster,behaviour\n1,600,0.0000,5.0000,0,-1\n601,1200,5.0000,10.0000,2,-1\n"
          "1201,1501,10.0000,12.5083,1,-1\n");
    mocapseg::Segmentation r = three_segments();
    for (const int i : {0, 1, 2}) r.segments[static_cast<std::size_t>(i)].behaviour = i == 1 ? 1 : 0;
    CHECK(split(mocapseg::to_csv(r), '\n')[3] == "1201,1501,10.0000,12.5083,1,0");
}

TEST_CASE("behaviours name the segments of every export, B<id> unless a name is given") {
    mocapseg::Segmentation r = three_segments();
    r.segments[0].behaviour = 0;
    r.segments[1].behaviour = 1;
    r.segments[2].behaviour = 0;
    r.behaviour_names = {"walk"};
    const Document d = xml_reader::parse(mocapseg::to_eaf(r, "take.amc", "2024-01-02T03:04:05Z"));
    std::vector<std::string> values;
    for (const Element* v : d.named("ANNOTATION_VALUE")) values.push_back(v->text);
    CHECK(values == std::vector<std::string>{"segment 1", "segment 2", "segment 3", "walk", "B1", "walk"});
    CHECK(split(mocapseg::to_labels(r), '\n')[1] == "5.000000\t10.000000\tB1");
    CHECK(mocapseg::to_text(r, "take.amc").find("cluster 2  behaviour B1") != std::string::npos);

    const auto j = nlohmann::json::parse(mocapseg::to_json(r, {}, "take.amc"));
    CHECK(j.at("segments").at(2).at("behaviour") == 0);
    CHECK(j.at("segments").at(2).at("cluster") == 1);
    const auto& behaviours = j.at("behaviours");
    REQUIRE(behaviours.size() == 2);
    CHECK(behaviours.at(0) == nlohmann::json::parse(R"({"id": 0, "name": "walk", "segments": 2, "frames": 901,
                                                       "seconds": 7.508333333333333})"));
    CHECK(behaviours.at(1).at("name") == "B1");
    CHECK(behaviours.at(1).at("frames") == 600);
    CHECK(behaviours.at(1).at("seconds") == Approx(5.0));
}

TEST_CASE("AtomicFile: invisible until committed, gone when abandoned") {
    const auto dir = cli_run::scratch("atomic");
    const std::string target = (dir / "out.txt").string();
    {
        mocapseg::AtomicFile file(target);
        file.write("first ");
        file.write(std::string(3u << 20, 'x'));   // larger than the buffer: written straight through
        file.write("last");
        CHECK_FALSE(fs::exists(target));
        CHECK(folder_listing(dir).size() == 1);   // the temporary file
        file.commit();
    }
    CHECK(folder_listing(dir) == std::set<std::string>{"out.txt"});
    const std::string content = test_support::read_text(target);
    CHECK(content.size() == 6 + (3u << 20) + 4);
    CHECK(content.rfind("first x", 0) == 0);
    CHECK(content.substr(content.size() - 5) == "xlast");

    {
        mocapseg::AtomicFile abandoned(target);
        abandoned.write("never seen");
        abandoned.close();
    }
    CHECK(test_support::read_text(target) == content);
    CHECK(folder_listing(dir) == std::set<std::string>{"out.txt"});

    mocapseg::AtomicFile moved_from(target);
    mocapseg::AtomicFile moved = std::move(moved_from);
    moved.write("moved");
    moved.commit();
    CHECK(test_support::read_text(target) == "moved");
    CHECK_THROWS_WITH(moved.commit(), Catch::Contains(target + ": cannot replace output file: it is already committed"));

    const std::string missing = (dir / "no" / "such" / "folder.txt").string();
    CHECK_THROWS_WITH(mocapseg::AtomicFile(missing), Catch::Contains(missing + ": cannot create output file"));
    CHECK_THROWS_WITH(mocapseg::write_file_atomically(missing, "x"), Catch::Contains(missing + ": cannot create output file"));
    mocapseg::write_file_atomically(target, "replaced");
    CHECK(test_support::read_text(target) == "replaced");
    CHECK(folder_listing(dir) == std::set<std::string>{"out.txt"});
}

TEST_CASE("TemporaryFolder: a private folder in its parent, removed with its contents") {
    const auto dir = cli_run::scratch("temporary-folder");
    fs::path made;
    {
        const mocapseg::TemporaryFolder folder("run-", dir);
        made = folder.path();
        CHECK(made.parent_path() == dir);
        CHECK(made.filename().string().rfind("run-", 0) == 0);
        CHECK(made.filename().string().size() == 4 + 6);
        CHECK((fs::status(made).permissions() & (fs::perms::group_all | fs::perms::others_all)) == fs::perms::none);
        fs::create_directories(made / "inner");
        std::ofstream(made / "inner" / "file.txt") << "content";
        const mocapseg::TemporaryFolder other("run-", dir);   // the same prefix, another folder
        CHECK(other.path() != made);
        CHECK(folder_listing(dir).size() == 2);
    }
    CHECK_FALSE(fs::exists(made));
    CHECK(folder_listing(dir).empty());
    const fs::path missing = dir / "no" / "such";
    CHECK_THROWS_WITH(mocapseg::TemporaryFolder("run-", missing), Catch::Contains(missing.string() + ": cannot make a temporary folder"));
}

TEST_CASE("mocapseg-cli --format eaf and --format labels") {
    const std::string sample = cli_run::quoted(test_support::sample_data("sample.amc"));
    const cli_run::Run json = cli_run::cli(sample);
    REQUIRE(json.status == 0);
    const std::size_t segments = nlohmann::json::parse(json.out).at("segments").size();

    const cli_run::Run eaf = cli_run::cli("--format eaf " + sample);
    REQUIRE(eaf.status == 0);
    const Document d = xml_reader::parse(eaf.out);
    CHECK(d.named("ALIGNABLE_ANNOTATION").size() == 2 * segments);   // a segments and a behaviours tier
    CHECK(d.named("MEDIA_DESCRIPTOR").empty());   // the motion file is no media ELAN can play

    const cli_run::Run video = cli_run::cli("--format eaf --media take.mp4 " + sample);
    REQUIRE(video.status == 0);
    const Document linked = xml_reader::parse(video.out);
    const Element& media = *linked.named("MEDIA_DESCRIPTOR").at(0);
    CHECK(media.attribute("RELATIVE_MEDIA_URL") == "./take.mp4");
    CHECK(media.attribute("MIME_TYPE") == "video/mp4");

    const cli_run::Run labels = cli_run::cli("--format labels " + sample);
    REQUIRE(labels.status == 0);
    CHECK(static_cast<std::size_t>(std::count(labels.out.begin(), labels.out.end(), '\n')) == segments);

    const cli_run::Run two = cli_run::cli("--format eaf " + sample + " " + sample);
    CHECK(two.status == 2);
    CHECK(two.err.find("--format eaf describes one recording, got 2 input files") != std::string::npos);
    CHECK(cli_run::cli("--format labels " + sample + " " + sample).status == 2);
    CHECK(cli_run::cli("--media take.mp4 " + sample).status == 2);   // --media only with eaf
}
