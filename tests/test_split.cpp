// SPDX-License-Identifier: MIT
// Per-segment motion files: names, exact pieces of hand-written files, pieces that the readers
// accept with the original values, byte-identical reassembly (LF and CRLF), refusing to overwrite
// (writing nothing), no partial or temporary files after a failure, and `mocapseg-cli --split`.
#include "cli_run.hpp"
#include "test_support.hpp"

#include <mocapseg/io/amc.hpp>
#include <mocapseg/io/asf.hpp>
#include <mocapseg/io/bvh.hpp>
#include <mocapseg/error.hpp>
#include <mocapseg/pipeline/segmenter.hpp>
#include <mocapseg/outputs/split.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <set>

namespace {

namespace fs = std::filesystem;
using test_support::read_text;

mocapseg::Segment segment(long start, long end, int cluster, int behaviour = -1) {
    mocapseg::Segment s;
    s.start_frame = start;
    s.end_frame = end;
    s.cluster = cluster;
    s.behaviour = behaviour;
    return s;
}

// A segmentation of just `segments`, its behaviours named `names` (none: B0, B1 ...).
mocapseg::Segmentation split_of(std::vector<mocapseg::Segment> segments, std::vector<std::string> names = {}) {
    mocapseg::Segmentation s;
    s.segments = std::move(segments);
    s.behaviour_names = std::move(names);
    return s;
}

// Lines with their '\n' (a last line without one stays without).
std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    for (std::size_t start = 0; start < text.size();) {
        const std::size_t end = text.find('\n', start);
        const std::size_t stop = end == std::string::npos ? text.size() : end + 1;
        lines.push_back(text.substr(start, stop - start));
        start = stop;
    }
    return lines;
}

std::string trimmed(const std::string& line) {
    std::size_t first = 0, last = line.size();
    while (first < last && std::isspace(static_cast<unsigned char>(line[first]))) ++first;
    while (last > first && std::isspace(static_cast<unsigned char>(line[last - 1]))) --last;
    return line.substr(first, last - first);
}

bool all_digits(const std::string& text) {
    return !text.empty() && std::all_of(text.begin(), text.end(), [](unsigned char c) { return std::isdigit(c); });
}

// `line` with its number replaced by `number`, keeping what surrounds it.
std::string renumbered(const std::string& line, long number) {
    const std::string digits = trimmed(line);
    const std::size_t at = line.find(digits);
    return line.substr(0, at) + std::to_string(number) + line.substr(at + digits.size());
}

struct Split {
    std::string header;  // AMC: before the first frame number; BVH: through the Frame Time line
    std::string body;
};

Split split_amc_text(const std::string& text) {
    Split s;
    bool in_body = false;
    for (const std::string& line : lines_of(text)) {
        in_body = in_body || all_digits(trimmed(line));
        (in_body ? s.body : s.header) += line;
    }
    return s;
}

Split split_bvh_text(const std::string& text) {
    Split s;
    bool in_body = false;
    for (const std::string& line : lines_of(text)) {
        (in_body ? s.body : s.header) += line;
        in_body = in_body || trimmed(line).rfind("Frame Time:", 0) == 0;
    }
    return s;
}

// Puts AMC pieces back together: each must carry the input's header and frames numbered from 1;
// numbering them back must give the input's frame blocks byte for byte.
void check_amc_reassembly(const std::string& input, const std::vector<std::string>& pieces,
                          const std::vector<mocapseg::Segment>& segments) {
    const Split original = split_amc_text(read_text(input));
    REQUIRE(pieces.size() == segments.size());
    std::string body;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const Split piece = split_amc_text(read_text(pieces[p]));
        REQUIRE(piece.header == original.header);
        long local = 0;
        for (const std::string& line : lines_of(piece.body)) {
            if (all_digits(trimmed(line))) {
                REQUIRE(std::stol(trimmed(line)) == ++local);
                body += renumbered(line, segments[p].start_frame - 1 + local);
            } else {
                body += line;
            }
        }
        REQUIRE(local == segments[p].end_frame - segments[p].start_frame + 1);
    }
    // The input's own numbers, which start at its first frame number.
    const long first_number = std::stol(trimmed(lines_of(original.body).front()));
    std::string original_renumbered;
    for (const std::string& line : lines_of(original.body))
        original_renumbered += all_digits(trimmed(line)) ? renumbered(line, std::stol(trimmed(line)) - first_number + 1) : line;
    CHECK(body == original_renumbered);
}

void check_bvh_reassembly(const std::string& input, const std::vector<std::string>& pieces,
                          const std::vector<mocapseg::Segment>& segments) {
    const Split original = split_bvh_text(read_text(input));
    REQUIRE(pieces.size() == segments.size());
    std::string body;
    for (std::size_t p = 0; p < pieces.size(); ++p) {
        const Split piece = split_bvh_text(read_text(pieces[p]));
        const std::string count = std::to_string(segments[p].end_frame - segments[p].start_frame + 1);
        std::string header = piece.header;
        const std::size_t at = header.find("Frames: " + count);
        REQUIRE(at != std::string::npos);
        header.replace(at, 8 + count.size(), "Frames: " + std::to_string(segments.back().end_frame));
        CHECK(header == original.header);
        body += piece.body;
    }
    CHECK(body == original.body);
}

std::set<std::string> folder_listing(const fs::path& dir) {
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename().string());
    return names;
}

std::set<std::string> file_names(const std::vector<std::string>& paths) {
    std::set<std::string> names;
    for (const std::string& p : paths) names.insert(fs::path(p).filename().string());
    return names;
}

}  // namespace

TEST_CASE("segment file names carry the behaviour") {
    // 86_01 as three segments, walk, jump, walk: ids 0, 1, 0 by first appearance.
    const std::vector<mocapseg::Segment> walk_jump_walk{segment(1, 550, 0, 0), segment(551, 1155, 1, 1),
                                                        segment(1156, 4579, 2, 0)};
    const mocapseg::Segmentation named = split_of(walk_jump_walk, {"walk", "jump on the spot"});
    CHECK(mocapseg::segment_file_name("data/86_01.amc", named, 0) == "86_01_seg01_walk_000001-000550.amc");
    CHECK(mocapseg::segment_file_name("data/86_01.amc", named, 1) == "86_01_seg02_jump-on-the-spot_000551-001155.amc");
    CHECK(mocapseg::segment_file_name("data/86_01.amc", named, 2) == "86_01_seg03_walk_001156-004579.amc");
    CHECK(mocapseg::split_paths("a/86_01.amc", split_of(walk_jump_walk), "out") ==
          std::vector<std::string>{"out/86_01_seg01_B0_000001-000550.amc", "out/86_01_seg02_B1_000551-001155.amc",
                                   "out/86_01_seg03_B0_001156-004579.amc"});
    // Segments not grouped into behaviours are named by their cluster; the extension is the input's.
    CHECK(mocapseg::segment_file_name("take.BVH", split_of({segment(1, 9, 2)}), 0) == "take_seg01_cluster-2_000001-000009.BVH");
    CHECK(mocapseg::segment_file_name("x.amc", split_of({segment(1000000, 1234567, 0, 11)}), 0) == "x_seg01_B11_1000000-1234567.amc");
}

TEST_CASE("behaviour names are made safe for file names") {
    const auto name_of = [](const std::string& behaviour) {
        const std::string file = mocapseg::segment_file_name("t.amc", split_of({segment(1, 2, 0, 0)}, {behaviour}), 0);
        const std::string prefix = "t_seg01_", suffix = "_000001-000002.amc";
        REQUIRE(file.size() > prefix.size() + suffix.size());
        REQUIRE(file.compare(0, prefix.size(), prefix) == 0);
        REQUIRE(file.compare(file.size() - suffix.size(), suffix.size(), suffix) == 0);
        return file.substr(prefix.size(), file.size() - prefix.size() - suffix.size());
    };
    CHECK(name_of("leg_kick") == "leg-kick");              // '_' separates the name's fields
    CHECK(name_of("../../etc/passwd") == "etc-passwd");    // never a path
    CHECK(name_of(".hidden") == "hidden");                 // never a hidden file
    CHECK(name_of("  Gehen, schnell!  ") == "Gehen-schnell");
    CHECK(name_of("Sprung über Hürde") == "Sprung-über-Hürde");   // UTF-8 letters stay
    CHECK(name_of("走る") == "走る");
    CHECK(name_of(std::string("a\x01\tb\xff\xfe:c*?\"<>|d")) == "a-b-c-d");   // controls, bytes not UTF-8, reserved
    CHECK(name_of("***") == "B0");                         // nothing left: the id
    CHECK(name_of("") == "B0");
    CHECK(name_of(std::string(100, 'a')) == std::string(64, 'a'));
    std::string accents;                                   // 40 two-byte characters: 32 fit in 64 bytes
    for (int i = 0; i < 40; ++i) accents += "\u00e9";
    CHECK(name_of(accents) == accents.substr(0, 64));
    CHECK(name_of("x" + accents) == "x" + accents.substr(0, 62));   // cut between characters, not inside one
    // Unicode spaces and invisible format characters are gaps too: no-break space, zero-width space,
    // right-to-left override, ideographic space, byte-order mark.
    CHECK(name_of("a\u00a0b\u200bc\u202ed\u3000e\ufefff") == "a-b-c-d-e-f");
}

TEST_CASE("a piece's file name stays within the 255 bytes of one name, the behaviour shortened first") {
    const std::string trial(200, 't');   // a long input name: 200 + "_seg01_" + "_000001-000002.amc"
    const std::string file = mocapseg::segment_file_name(trial + ".amc", split_of({segment(1, 2, 0, 0)}, {std::string(100, 'w')}), 0);
    CHECK(file == trial + "_seg01_" + std::string(255 - 200 - 7 - 18, 'w') + "_000001-000002.amc");
    CHECK(file.size() == 255);
}

TEST_CASE("pieces of more than 99 segments are numbered so that they sort in order") {
    std::vector<mocapseg::Segment> segments;
    for (long i = 0; i < 120; ++i) segments.push_back(segment(i + 1, i + 1, 0, static_cast<int>(i % 3)));
    const std::vector<std::string> paths = mocapseg::split_paths("t.amc", split_of(segments), "out");
    CHECK(fs::path(paths.front()).filename() == "t_seg001_B0_000001-000001.amc");
    CHECK(fs::path(paths[99]).filename() == "t_seg100_B0_000100-000100.amc");
    CHECK(std::is_sorted(paths.begin(), paths.end()));
    CHECK(std::set<std::string>(paths.begin(), paths.end()).size() == paths.size());
}

TEST_CASE("an AMC file splits into pieces with the header and frames renumbered from 1") {
    const auto dir = cli_run::scratch("split-tiny-amc");
    const std::vector<mocapseg::Segment> segments = {segment(1, 1, 0), segment(2, 3, 1)};
    const auto written = mocapseg::split_motion_file(test_support::test_data("tiny.amc"), split_of(segments), dir.string());
    REQUIRE(written.size() == 2);
    const std::string header = "# tiny hand-written motion for tiny.asf\n:FULLY-SPECIFIED\n:DEGREES\n";
    CHECK(read_text(written[0]) == header + "1\nroot 1 2 3 10 20 30\nfemur -34.8715 -13.608 -82.0038\ntibia 40.5\nspine 1e-3 -2\n");
    CHECK(read_text(written[1]) == header +
                                   "1\nroot 1.5 2 3 11 21 31   \nspine 0 -0.25\n\ntibia 41\nfemur 1 2 3\n"
                                   "2\nroot 0 0 0 0 0 0\nfemur 4 5 6\ntibia -1.39149e-015\nspine 7 8\n");
    CHECK(folder_listing(dir) == std::set<std::string>{"tiny_seg01_cluster-0_000001-000001.amc",
                                                      "tiny_seg02_cluster-1_000002-000003.amc"});
    check_amc_reassembly(test_support::test_data("tiny.amc"), written, segments);
}

TEST_CASE("a BVH file splits into pieces with the hierarchy and Frames updated") {
    for (const char* name : {"tiny.bvh", "tiny_crlf.bvh"}) {
        INFO(name);
        const auto dir = cli_run::scratch(std::string("split-") + name);
        const std::string input = test_support::test_data(name);
        const std::vector<mocapseg::Segment> segments = {segment(1, 2, 0), segment(3, 3, 4)};
        const auto written = mocapseg::split_motion_file(input, split_of(segments), dir.string());
        check_bvh_reassembly(input, written, segments);
        const mocapseg::BvhMotion whole = mocapseg::read_bvh(input);
        for (std::size_t p = 0; p < written.size(); ++p) {
            const mocapseg::BvhMotion piece = mocapseg::read_bvh(written[p]);
            const long length = segments[p].end_frame - segments[p].start_frame + 1;
            REQUIRE(piece.values.rows() == length);
            CHECK(piece.values == whole.values.middleRows(segments[p].start_frame - 1, length));
            CHECK(piece.frame_time == whole.frame_time);
            CHECK(piece.hierarchy.channel_count == whole.hierarchy.channel_count);
        }
        if (std::string(name) == "tiny_crlf.bvh") CHECK(read_text(written[1]).find("Frames: 1\r\n") != std::string::npos);
    }
}

TEST_CASE("pieces of a segmented recording read back as the original frames") {
    const std::string input = test_support::sample_data("sample.amc");
    const mocapseg::Segmentation r = mocapseg::segment_file(input, {});
    REQUIRE(r.segments.size() > 2);
    const auto dir = cli_run::scratch("split-sample");
    const auto written = mocapseg::split_motion_file(input, r, (dir / "new" / "folder").string());
    CHECK(folder_listing(dir / "new" / "folder") == file_names(written));   // created, no temporary files left
    check_amc_reassembly(input, written, r.segments);
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(test_support::sample_data("sample.asf"));
    const mocapseg::AmcMotion whole = mocapseg::read_amc(input, skeleton);
    for (std::size_t p = 0; p < written.size(); ++p) {
        const mocapseg::AmcMotion piece = mocapseg::read_amc(written[p], skeleton);
        const long length = r.segments[p].end_frame - r.segments[p].start_frame + 1;
        REQUIRE(piece.values.rows() == length);
        CHECK(piece.frame_numbers.front() == 1);
        CHECK(piece.values == whole.values.middleRows(r.segments[p].start_frame - 1, length));
    }
}

TEST_CASE("CMU 86_01 (CRLF) splits byte for byte") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const std::string input = test_support::cmu_data("86_01.amc");
    const std::vector<mocapseg::Segment> segments = {segment(1, 550, 0, 0), segment(551, 1155, 1, 1), segment(1156, 4579, 2, 0)};
    const auto dir = cli_run::scratch("split-86_01");
    const auto written = mocapseg::split_motion_file(input, split_of(segments, {"walk", "jump"}), dir.string());
    CHECK(fs::path(written[1]).filename() == "86_01_seg02_jump_000551-001155.amc");
    CHECK(read_text(written[1]).find("\r\n1\r\nroot ") != std::string::npos);
    check_amc_reassembly(input, written, segments);
}

TEST_CASE("split refuses to overwrite and then writes nothing") {
    const auto dir = cli_run::scratch("split-refuse");
    const std::string input = test_support::test_data("tiny.amc");
    const std::vector<mocapseg::Segment> segments = {segment(1, 1, 0), segment(2, 3, 1)};
    const fs::path existing = dir / "tiny_seg02_cluster-1_000002-000003.amc";
    { std::ofstream(existing) << "keep me"; }
    CHECK_THROWS_WITH(mocapseg::split_motion_file(input, split_of(segments), dir.string()),
                      Catch::Contains(existing.string() + ": already exists") && Catch::Contains("option 'force'"));
    CHECK(folder_listing(dir) == std::set<std::string>{existing.filename().string()});   // not even piece 1
    CHECK(read_text(existing) == "keep me");

    mocapseg::SplitOptions force;
    force.overwrite = true;
    const auto written = mocapseg::split_motion_file(input, split_of(segments), dir.string(), force);
    CHECK(folder_listing(dir) == file_names(written));
    CHECK(read_text(existing).rfind("# tiny hand-written motion", 0) == 0);
}

TEST_CASE("split of segments that do not fit the file writes nothing") {
    const std::string input = test_support::test_data("tiny.amc");
    SECTION("segments end before the file does") {
        const auto dir = cli_run::scratch("split-short");
        CHECK_THROWS_WITH(mocapseg::split_motion_file(input, split_of({segment(1, 1, 0)}), dir.string()),
                          Catch::Contains("tiny.amc: cannot split: the file has more frames than the segments cover (1)"));
        CHECK(folder_listing(dir).empty());   // the finished first piece was a temporary file, and is gone
    }
    SECTION("segments go past the end of the file") {
        const auto dir = cli_run::scratch("split-long");
        CHECK_THROWS_WITH(mocapseg::split_motion_file(input, split_of({segment(1, 2, 0), segment(3, 5, 1)}), dir.string()),
                          Catch::Contains("tiny.amc: cannot split: the file has 3 frames, the segments cover 5"));
        CHECK(folder_listing(dir).empty());
    }
    SECTION("segments with a gap") {
        const auto dir = cli_run::scratch("split-gap");
        CHECK_THROWS_WITH(mocapseg::split_motion_file(input, split_of({segment(1, 1, 0), segment(3, 3, 1)}), dir.string()),
                          Catch::Contains("tiny.amc: cannot split: segment 2 covers frames 3-3") &&
                              Catch::Contains("starting at 2"));
        CHECK(folder_listing(dir).empty());
    }
    SECTION("no segments") {
        CHECK_THROWS_WITH(mocapseg::split_motion_file(input, split_of({}), "unused"), Catch::Contains("tiny.amc: cannot split: there are no segments"));
        CHECK_FALSE(fs::exists("unused"));
    }
    SECTION("not a motion file") {
        CHECK_THROWS_WITH(mocapseg::split_motion_file(test_support::test_data("tiny.asf"), split_of({segment(1, 1, 0)}), "unused"),
                          Catch::Contains("tiny.asf: cannot split: expected a .amc or .bvh file"));
    }
    SECTION("a BVH file without MOTION") {
        const auto dir = cli_run::scratch("split-no-motion");
        CHECK_THROWS_WITH(mocapseg::split_motion_file(test_support::test_data("bad_no_motion.bvh"), split_of({segment(1, 1, 0)}), dir.string()),
                          Catch::Contains("bad_no_motion.bvh:10: expected MOTION after the hierarchy"));
        CHECK(folder_listing(dir).empty());
    }
}

TEST_CASE("mocapseg-cli --split writes one file per segment and refuses to overwrite") {
    const auto dir = cli_run::scratch("split-cli");
    const std::string sample = cli_run::quoted(test_support::sample_data("sample.amc"));
    const std::string folder = cli_run::quoted((dir / "pieces").string());
    const cli_run::Run first = cli_run::cli("--split " + folder + " " + sample);
    REQUIRE(first.status == 0);
    const auto result = nlohmann::json::parse(first.out);
    std::set<std::string> expected;   // sample_seg<NN>_B<id>_<first>-<last>.amc, from the JSON's segments
    int number = 0;
    for (const auto& s : result.at("segments")) {
        char name[96];
        std::snprintf(name, sizeof name, "sample_seg%02d_B%d_%06ld-%06ld.amc", ++number, s.at("behaviour").get<int>(),
                      s.at("start_frame").get<long>(), s.at("end_frame").get<long>());
        expected.insert(name);
    }
    REQUIRE(expected.size() == 6);
    const std::string first_piece = (dir / "pieces" / *expected.begin()).string();
    expected.insert("sample.asf");   // the skeleton, so that each piece segments as it is
    CHECK(folder_listing(dir / "pieces") == expected);
    CHECK(read_text((dir / "pieces" / "sample.asf").string()) == read_text(test_support::sample_data("sample.asf")));
    const cli_run::Run piece = cli_run::cli("--format csv " + cli_run::quoted(first_piece));
    CHECK(piece.status == 0);
    CHECK(piece.err.empty());

    { std::ofstream(first_piece, std::ios::trunc) << "changed"; }
    const cli_run::Run again = cli_run::cli("--split " + folder + " -o " + cli_run::quoted((dir / "r.json").string()) + " " + sample);
    CHECK(again.status == 1);
    CHECK(again.err.find(first_piece + ": already exists") != std::string::npos);
    CHECK_FALSE(fs::exists(dir / "r.json"));   // refused before anything was written
    CHECK(read_text(first_piece) == "changed");

    const cli_run::Run forced = cli_run::cli("--split " + folder + " --force " + sample);
    CHECK(forced.status == 0);
    CHECK(read_text(first_piece).rfind("# mocapseg synthetic motion", 0) == 0);
    CHECK(folder_listing(dir / "pieces") == expected);

    CHECK(cli_run::cli("--force " + sample).status == 2);   // --force needs --split
}

TEST_CASE("mocapseg-cli --split names each piece after its behaviour") {
    // The sample is walk, jump, walk, punch, leg_kick, squat (5 s each, io/synthetic.hpp): behaviour
    // ids by first appearance 0, 1, 0, 2, 3, 4, named here by the motion each one is.
    const auto dir = cli_run::scratch("split-behaviours");
    const fs::path names = dir / "names.txt";
    { std::ofstream(names) << "B0 walk\nB1 jump\nB2 punch\nB3 leg_kick\nB4 squat\n"; }
    const std::vector<std::string> sequence{"walk", "jump", "walk", "punch", "leg-kick", "squat"};
    // A second input, the same motion rotated to start at the punch (frame 1801), frames renumbered:
    // alone its ids would start again at B0 (its punch would be called "walk"); with
    // --shared-behaviours each motion keeps its name.
    {
        std::ifstream in(test_support::sample_data("sample.amc"));
        std::string header, line;
        std::vector<std::string> frames;
        while (std::getline(in, line)) {
            const bool number = !line.empty() && line.find_first_not_of("0123456789") == std::string::npos;
            if (number) frames.emplace_back();
            if (frames.empty()) header += line + "\n";
            else if (!number) frames.back() += line + "\n";
        }
        REQUIRE(frames.size() == 3600);
        std::rotate(frames.begin(), frames.begin() + 1800, frames.end());
        std::ofstream out(dir / "again.amc");
        out << header;
        for (std::size_t f = 0; f < frames.size(); ++f) out << f + 1 << "\n" << frames[f];
    }
    const std::vector<std::string> rotated{"punch", "leg-kick", "squat", "walk", "jump", "walk"};
    const cli_run::Run r = cli_run::cli("--split " + cli_run::quoted((dir / "pieces").string()) + " --shared-behaviours" +
                                        " --behaviour-names " + cli_run::quoted(names.string()) + " --asf " +
                                        cli_run::quoted(test_support::sample_data("sample.asf")) + " " +
                                        cli_run::quoted(test_support::sample_data("sample.amc")) + " " +
                                        cli_run::quoted((dir / "again.amc").string()));
    REQUIRE(r.status == 0);
    for (const std::string trial : {"sample", "again"}) {
        INFO(trial);
        const std::vector<std::string>& motions = trial == "sample" ? sequence : rotated;
        std::vector<std::string> pieces;   // in name order
        for (const std::string& file : folder_listing(dir / "pieces"))
            if (file.rfind(trial + "_seg", 0) == 0) pieces.push_back(file);
        REQUIRE(pieces.size() == motions.size());
        long next = 1;   // the pieces tile the recording's 3600 frames in order
        for (std::size_t i = 0; i < pieces.size(); ++i) {
            INFO(pieces[i]);
            // <trial>_seg<NN>_<behaviour>_<first>-<last>.amc
            const std::string rest = pieces[i].substr(trial.size() + 4);
            CHECK(rest.substr(0, 3) == (i < 9 ? "0" : "") + std::to_string(i + 1) + "_");
            const std::size_t frames_at = rest.rfind('_');
            CHECK(rest.substr(3, frames_at - 3) == motions[i]);
            CHECK(std::stol(rest.substr(frames_at + 1, 6)) == next);
            next = std::stol(rest.substr(frames_at + 8, 6)) + 1;
            CHECK(rest.substr(rest.size() - 4) == ".amc");
        }
        CHECK(next == 3601);
    }
}

TEST_CASE("AMC pieces get their skeleton beside them and segment as they are") {
    const std::string input = test_support::sample_data("sample.amc");
    const mocapseg::Segmentation r = mocapseg::segment_file(input, {});
    const auto dir = cli_run::scratch("split-skeleton");
    mocapseg::SplitOptions options;
    options.skeleton = test_support::sample_data("sample.asf");
    const auto written = mocapseg::split_motion_file(input, r, dir.string(), options);
    REQUIRE(written.size() == r.segments.size() + 1);
    CHECK(written.back() == (dir / "sample.asf").string());
    CHECK(written.back() == mocapseg::split_skeleton_path(input, dir.string()));
    for (std::size_t p = 0; p + 1 < written.size(); ++p) {
        CHECK(mocapseg::find_skeleton(written[p]) == written.back());
        CHECK(mocapseg::segment_file(written[p], {}).frames == r.segments[p].end_frame - r.segments[p].start_frame + 1);
    }
    // The same skeleton already there is no conflict; another one is refused, and nothing is written.
    const auto same = cli_run::scratch("split-skeleton-same");
    fs::copy_file(options.skeleton, same / "sample.asf");
    CHECK(mocapseg::split_motion_file(input, r, same.string(), options).size() == written.size());
    const auto other = cli_run::scratch("split-skeleton-other");
    { std::ofstream(other / "sample.asf") << "another skeleton"; }
    CHECK_THROWS_WITH(mocapseg::split_motion_file(input, r, other.string(), options),
                      Catch::Contains("sample.asf: already exists and is another skeleton"));
    CHECK(folder_listing(other) == std::set<std::string>{"sample.asf"});
    CHECK(mocapseg::split_skeleton_path("/data/86_01.amc", "out") == (fs::path("out") / "86.asf").string());
}

TEST_CASE("split refuses an input that changed after it was segmented, writing nothing") {
    const auto dir = cli_run::scratch("split-changed");
    const fs::path input = dir / "tiny.amc";
    fs::copy_file(test_support::test_data("tiny.amc"), input);
    const std::vector<mocapseg::Segment> segments = {segment(1, 1, 0), segment(2, 3, 1)};
    mocapseg::SplitOptions as_read;
    as_read.skeleton = test_support::test_data("tiny.asf");   // read with, not copied
    as_read.copy_skeleton = false;
    as_read.expected = mocapseg::stamp_of(input.string());
    // The same length, one value changed to one the segmentation never saw: only the stamp tells.
    std::string text = read_text(input);
    const std::size_t digit = text.find_last_of("0123456789");
    REQUIRE(digit != std::string::npos);
    text[digit] = text[digit] == '9' ? '8' : '9';
    const fs::path pieces = dir / "pieces";
    { std::ofstream(input, std::ios::binary | std::ios::trunc) << text; }
    fs::last_write_time(input, fs::last_write_time(input) + std::chrono::seconds(1));
    CHECK_THROWS_WITH(mocapseg::split_motion_file(input.string(), split_of(segments), pieces.string(), as_read),
                      input.string() + ": cannot split: the file changed after it was segmented; run again");
    CHECK_FALSE(fs::exists(pieces));
    // Unchanged since its stamp, it splits.
    as_read.expected = mocapseg::stamp_of(input.string());
    CHECK(mocapseg::split_motion_file(input.string(), split_of(segments), pieces.string(), as_read).size() == 2);
}

TEST_CASE("an AMC whose skeleton cannot be found is refused, writing nothing: its frames are read with it") {
    const auto dir = cli_run::scratch("split-no-skeleton");
    const fs::path input = dir / "tiny.amc";
    fs::copy_file(test_support::test_data("tiny.amc"), input);
    const fs::path pieces = dir / "pieces";
    CHECK_THROWS_WITH(mocapseg::split_motion_file(input.string(), split_of({segment(1, 3, 0)}), pieces.string()),
                      Catch::StartsWith(input.string() + ": no skeleton found"));
    CHECK_FALSE(fs::exists(pieces));
}

TEST_CASE("a trial name too long for its pieces' names is refused before anything is written") {
    const std::string long_trial(239, 't');
    CHECK_THROWS_WITH(mocapseg::check_splittable("/data/" + long_trial + ".amc"),
                      Catch::Contains("longer than 255 bytes") && Catch::Contains("at most 229 bytes"));
    CHECK_NOTHROW(mocapseg::check_splittable("/data/" + std::string(229, 't') + ".amc"));
    CHECK_THROWS_WITH(mocapseg::segment_file_name(long_trial + ".amc", split_of({segment(1, 2, 0, 0)}), 0),
                      Catch::Contains("longer than 255 bytes"));
    CHECK_THROWS_WITH(mocapseg::check_splittable("notes.txt"), Catch::Contains("expected a .amc or .bvh file"));

    const auto dir = cli_run::scratch("split-long-name");
    const fs::path input = dir / (long_trial + ".amc");
    fs::copy_file(test_support::sample_data("sample.amc"), input);
    fs::copy_file(test_support::sample_data("sample.asf"), dir / "sample.asf");
    const cli_run::Run r = cli_run::cli("--split " + cli_run::quoted((dir / "pieces").string()) + " " +
                                        cli_run::quoted(input.string()));
    CHECK(r.status == 1);
    CHECK(r.err.find("longer than 255 bytes") != std::string::npos);
    CHECK(r.out.empty());
    CHECK_FALSE(fs::exists(dir / "pieces"));
}

TEST_CASE("split of two inputs whose skeletons differ but would share one copy is refused, writing nothing") {
    const auto dir = cli_run::scratch("split-two-skeletons");
    for (const char* sub : {"a", "b"}) {
        fs::create_directories(dir / sub);
        fs::copy_file(test_support::sample_data("sample.amc"), dir / sub / (std::string(sub) == "a" ? "86_01.amc" : "86_09.amc"));
        fs::copy_file(test_support::sample_data("sample.asf"), dir / sub / "86.asf");
    }
    const std::string inputs = cli_run::quoted((dir / "a" / "86_01.amc").string()) + " " +
                               cli_run::quoted((dir / "b" / "86_09.amc").string());
    // The same skeleton twice: one copy, and both sets of pieces read with it.
    const cli_run::Run same = cli_run::cli("--split " + cli_run::quoted((dir / "same").string()) + " " + inputs);
    INFO(same.err);
    CHECK(same.status == 0);
    CHECK(read_text((dir / "same" / "86.asf").string()) == read_text(test_support::sample_data("sample.asf")));
    // b's skeleton changed (a longer bone): its pieces beside a's skeleton would read wrongly.
    { std::ofstream(dir / "b" / "86.asf", std::ios::app) << "\n"; }
    std::string changed = read_text((dir / "b" / "86.asf").string());
    changed.replace(changed.find("length"), 6, "length 2.0 #");
    { std::ofstream(dir / "b" / "86.asf", std::ios::trunc) << changed; }
    const cli_run::Run differ = cli_run::cli("--split " + cli_run::quoted((dir / "differ").string()) + " " + inputs);
    CHECK(differ.status == 1);
    CHECK(differ.err.find("86.asf: would be the skeleton of") != std::string::npos);
    CHECK(differ.err.find("which differ") != std::string::npos);
    CHECK(differ.out.empty());
    CHECK_FALSE(fs::exists(dir / "differ"));
}

TEST_CASE("split of standard input is refused before it is read") {
    const auto dir = cli_run::scratch("split-stdin");
    const cli_run::Run r = cli_run::cli("--split " + cli_run::quoted((dir / "pieces").string()) +
                                        " --input-format amc --asf " +
                                        cli_run::quoted(test_support::sample_data("sample.asf")) + " - < " +
                                        cli_run::quoted(test_support::sample_data("sample.amc")));
    CHECK(r.status == 2);
    CHECK(r.err.find("standard input") != std::string::npos);
    CHECK(r.err.find("extension") == std::string::npos);
    CHECK_FALSE(fs::exists(dir / "pieces"));
}
