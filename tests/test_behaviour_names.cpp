// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/io/behaviour_names.hpp"
#include "mocapseg/result.hpp"

#include "test_support.hpp"

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace {

// Writes `text` to a fresh file of this test process and returns its path.
std::string names_file(const std::string& text) {
    static int count = 0;
    const auto path = std::filesystem::temp_directory_path() /
                      ("mocapseg-names-" + std::to_string(::getpid()) + "-" + std::to_string(count++) + ".txt");
    std::ofstream(path, std::ios::binary) << text;
    return path.string();
}

}  // namespace

TEST_CASE("names by id, with or without the B, comments and blank lines skipped, CRLF too") {
    const std::string path = names_file("# my take\r\nB0 walk\r\n\r\n  2\tjump on the spot  \r\nb1 punch\r\n");
    const std::vector<std::string> names = mocapseg::read_behaviour_names(path);
    CHECK(names == std::vector<std::string>{"walk", "punch", "jump on the spot"});
    std::filesystem::remove(path);
}

TEST_CASE("outputs use a given name and B<id> for the rest") {
    mocapseg::Segmentation s;
    s.behaviour_names = {"walk", "", "jump"};
    CHECK(mocapseg::behaviour_name(s, 0) == "walk");
    CHECK(mocapseg::behaviour_name(s, 1) == "B1");
    CHECK(mocapseg::behaviour_name(s, 2) == "jump");
    CHECK(mocapseg::behaviour_name(s, 7) == "B7");
    mocapseg::Segment grouped, ungrouped;
    grouped.behaviour = 2;
    ungrouped.cluster = 4;
    CHECK(mocapseg::segment_name(s, grouped) == "jump");
    CHECK(mocapseg::segment_name(s, ungrouped) == "cluster 4");   // the paper method's k-means cluster
    s.segments = {grouped, mocapseg::Segment{}};
    s.segments[1].start_frame = 7;
    CHECK(mocapseg::segment_name(s, s.segments[1]) == "segment 1");  // the kernel method's: its place
}

TEST_CASE("behaviour totals add up each behaviour's segments, frames and seconds") {
    mocapseg::Segmentation s;
    s.fps = 10;
    const auto add = [&](long first, long last, int behaviour) {
        mocapseg::Segment g;
        g.start_frame = first;
        g.end_frame = last;
        g.start_s = (first - 1) / 10.0;
        g.end_s = last / 10.0;
        g.behaviour = behaviour;
        s.segments.push_back(g);
    };
    add(1, 30, 0);
    add(31, 50, 1);
    add(51, 100, 0);
    const auto totals = mocapseg::behaviour_totals(s);
    REQUIRE(totals.size() == 2);
    CHECK(totals[0].id == 0);
    CHECK(totals[0].segments == 2);
    CHECK(totals[0].frames == 80);
    CHECK(totals[0].seconds == Approx(8.0));
    CHECK(totals[1].id == 1);
    CHECK(totals[1].frames == 20);
}

TEST_CASE("malformed names files are refused naming the file and line") {
    const auto refused = [](const std::string& text, const std::string& message) {
        const std::string path = names_file(text);
        INFO(text);
        CHECK_THROWS_WITH(mocapseg::read_behaviour_names(path), Catch::Contains(path + ":" + message));
        std::filesystem::remove(path);
    };
    refused("B0 walk\nwalk B1\n", "2: expected 'B<id> name' (e.g. 'B0 walk'), found 'walk B1'");
    refused("B0\n", "1: expected a name after B0, found none");
    refused("B-1 back\n", "1: expected 'B<id> name'");
    refused("B0 walk\nB0 run\n", "2: B0 is named twice ('walk' and 'run')");
    refused("B99999999 far\n", "1: expected a behaviour id of at most 1000000, found 99999999");
    refused("B0x walk\n", "1: expected 'B<id> name'");
    CHECK_THROWS_WITH(mocapseg::read_behaviour_names("/no/such/names.txt"), Catch::Contains("/no/such/names.txt"));
}

TEST_CASE("a name must be printable UTF-8: Latin-1 bytes and control characters are refused with their line") {
    const auto refused = [](const std::string& text, const std::string& message) {
        const std::string path = names_file(text);
        INFO(text);
        CHECK_THROWS_WITH(mocapseg::read_behaviour_names(path),
                          Catch::Contains(path + ":" + message) && Catch::Contains("printable UTF-8"));
        std::filesystem::remove(path);
    };
    refused("B0 walk\nB1 \xc4" "bung\n", "2: ");    // Latin-1 "Übung"
    refused("B0 a\tb\n", "1: ");                     // a TAB would split a label track's fields
    refused("B0 \x1b[31mred\n", "1: ");              // ESC, BEL and CR would reach a terminal raw
    refused("B0 bell\x07\n", "1: ");
    refused("B0 car\rriage\n", "1: ");
    const std::string path = names_file("B0 \xc3\x9c" "bung\nB1 \xe8\xb7\xb3\n");   // UTF-8 "Übung", a CJK name
    CHECK(mocapseg::read_behaviour_names(path) == std::vector<std::string>{"\xc3\x9c" "bung", "\xe8\xb7\xb3"});
    std::filesystem::remove(path);
}

TEST_CASE("errors quote at most the first 80 characters of a long line or name") {
    const std::string long_text(500000, 'x');
    for (const std::string& text : {long_text + "\n", "B0 " + long_text + "\nB0 " + long_text + "\n"}) {
        const std::string path = names_file(text);
        try {
            mocapseg::read_behaviour_names(path);
            FAIL("accepted");
        } catch (const mocapseg::Error& e) {
            CHECK(std::string(e.what()).size() < path.size() + 400);
        }
        std::filesystem::remove(path);
    }
}
