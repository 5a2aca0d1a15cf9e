// SPDX-License-Identifier: MIT
// Inputs that once broke the readers or the output (found by the fuzz/ harnesses and the fault
// tests), kept as regression tests: tests/data/fuzz_*. Each must now fail with a mocapseg::Error
// naming the file and line -- or, for output, succeed -- instead of undefined behaviour, unbounded
// memory or an exception of another type.
#include "test_support.hpp"

#include <mocapseg/io/amc.hpp>
#include <mocapseg/io/asf.hpp>
#include <mocapseg/io/bvh.hpp>
#include <mocapseg/io/scene.hpp>
#include <mocapseg/error.hpp>
#include <mocapseg/base/atomic_file.hpp>
#include <mocapseg/outputs/formats.hpp>
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <unistd.h>

namespace {

using test_support::test_data;

mocapseg::Skeleton tiny() { return mocapseg::read_asf(test_data("tiny.asf")); }

mocapseg::AmcMotion read_tiny_amc(const std::string& name) { return mocapseg::read_amc(test_data(name), tiny()); }

// A file of one line of `length` bytes 'a' in the temp folder; removed when destroyed.
struct LongLineFile {
    std::filesystem::path path;
    LongLineFile(const std::string& name, const std::string& head, std::size_t length)
        : path(std::filesystem::temp_directory_path() / (std::to_string(::getpid()) + "-" + name)) {
        std::ofstream out(path, std::ios::binary);
        out << head << std::string(length, 'a') << "\n";
    }
    ~LongLineFile() { std::filesystem::remove(path); }
};

}  // namespace

TEST_CASE("a frame number of LONG_MAX is followed by an error, not a signed overflow") {
    REQUIRE_THROWS_AS(read_tiny_amc("fuzz_frame_number_max.amc"), mocapseg::Error);
    REQUIRE_THROWS_WITH(read_tiny_amc("fuzz_frame_number_max.amc"),
                        Catch::Contains("fuzz_frame_number_max.amc:8: expected frame number 9223372036854775808, found 2"));
}

TEST_CASE("a NUL byte is reported on its line by every reader") {
    REQUIRE_THROWS_WITH(read_tiny_amc("fuzz_nul.amc"), Catch::Contains("fuzz_nul.amc:4: expected text, found a NUL byte"));
    REQUIRE_THROWS_WITH(mocapseg::read_bvh(test_data("fuzz_nul.bvh")),
                        Catch::Contains("fuzz_nul.bvh:5: expected text, found a NUL byte"));
    REQUIRE_THROWS_WITH(mocapseg::read_asf(test_data("fuzz_nul.asf")),
                        Catch::Contains("fuzz_nul.asf:4: expected text, found a NUL byte"));
    std::istringstream in(std::string(":version 1.10\n\0", 15));
    REQUIRE_THROWS_WITH(mocapseg::parse_asf(in, "stream.asf"), Catch::Contains("stream.asf:2: expected text, found a NUL byte"));
}

TEST_CASE("control and non-UTF-8 bytes in a bone name are escaped in the message") {
    REQUIRE_THROWS_WITH(read_tiny_amc("fuzz_control_bytes.amc"),
                        Catch::Contains("fuzz_control_bytes.amc:4: expected a bone of the skeleton, found unknown bone "
                                        "'\\x1B[2J\\xFF\\xFE'"));
    REQUIRE_THROWS_WITH(mocapseg::read_bvh(test_data("fuzz_joint_name_bytes.bvh")),
                        Catch::Contains("fuzz_joint_name_bytes.bvh:3: expected '{' after ROOT 'Hips\\x1B\\xDC', found '\\xDC{'"));
    // Well-formed UTF-8 is kept as it is.
    std::istringstream in(":bonedata\nbegin\nname bone\nend\n:hierarchy\nbegin\nroot sch\xC3\xA4" "del\nend\n");
    REQUIRE_THROWS_WITH(mocapseg::parse_asf(in, "utf8.asf"),
                        Catch::Contains("utf8.asf:7: expected a bone of :bonedata in the hierarchy, found 'sch\xC3\xA4" "del'"));
}

TEST_CASE("overlong lines are refused in bounded memory") {
    const LongLineFile asf("long.asf", ":name ", std::size_t{1} << 20);
    REQUIRE_THROWS_WITH(mocapseg::read_asf(asf.path.string()),
                        Catch::Contains(asf.path.string() + ":1: expected lines shorter than 1 MiB"));
    const LongLineFile amc("long.amc", "", std::size_t{1} << 20);
    REQUIRE_THROWS_WITH(mocapseg::read_amc(amc.path.string(), tiny()),
                        Catch::Contains(amc.path.string() + ":1: expected lines shorter than 1 MiB"));
    // BVH motion lines of many channels are long, so its reader allows 64 MiB before giving up.
    const LongLineFile bvh("long.bvh", "HIERARCHY ", std::size_t{64} << 20);
    REQUIRE_THROWS_WITH(mocapseg::read_bvh(bvh.path.string()),
                        Catch::Contains(bvh.path.string() + ":1: expected lines shorter than 64 MiB"));
}

TEST_CASE("a BVH Frame Time of 1e308 s is refused instead of giving infinite segment times") {
    mocapseg::Options options;
    options.method = mocapseg::Method::paper;
    options.clips.length = 2;
    options.kmeans.clusters = 2;
    const std::string path = test_data("fuzz_frame_time_huge.bvh");
    REQUIRE_THROWS_WITH(mocapseg::segment_file(path, options),
                        Catch::Contains(path + ": frame rate 1e-308 is too small: the times of 10 frames overflow"));
}

TEST_CASE("JSON output of an input whose name is not UTF-8 is valid JSON, not an exception") {
    mocapseg::Segmentation result;
    result.frames = 30;
    result.fps = 120.0;
    result.clips = 2;
    result.segments.push_back({1, 30, 0.0, 0.25, 0});
    const std::string json = mocapseg::to_json(result, mocapseg::parameters(mocapseg::Options{}), "caf\xE9.amc");
    CHECK(nlohmann::json::parse(json).at("input") == "caf\xEF\xBF\xBD.amc");  // U+FFFD REPLACEMENT CHARACTER
}

TEST_CASE("a path of thousands of bytes is shown shortened in a message, its start and its file name kept") {
    // 3,000 bytes that are not UTF-8 are 12,000 characters as \xFF; two such paths in one message
    // made 24 kB of a one-line error.
    const std::string path = "/" + std::string(3000, '\xFF') + "/take.json";
    std::string expected = "/";                                          // the first 60 characters ...
    for (int i = 0; i < 59; ++i) expected += "\\xFF";
    expected += "\u2026";
    for (int i = 0; i < 130; ++i) expected += "\\xFF";                   // ... and the last 140
    expected += "/take.json";
    const std::string message = mocapseg::Error(path, 7, "expected X, found Y").what();
    CHECK(message == expected + ":7: expected X, found Y");
    try {
        mocapseg::check_outputs({path}, {path});
        FAIL("an output that is its own input was accepted");
    } catch (const mocapseg::Error& e) {
        CHECK(std::string(e.what()) ==
              expected + ": is also an input (" + expected + "); refusing to overwrite it, choose another output name");
    }
    // A path of 200 characters is still shown whole.
    const std::string short_enough(200, 'p');
    CHECK(std::string(mocapseg::Error(short_enough, "m").what()) == short_enough + ": m");
}

TEST_CASE("a Collada file that fails one of Assimp's internal checks is an error naming it, not an abort") {
    if (!mocapseg::scene_reader_available()) {
        WARN("skipped: this build reads no scenes (MOCAPSEG_WITH_ASSIMP is OFF)");
        return;
    }
    // fuzz-scene's find: an animation whose keys outrun its values (ColladaLoader.cpp:1743), on
    // which Debian's Assimp, built with its checks on, called abort().
    const std::string path = test_data("fuzz_scene_assimp_check.dae");
    try {
        mocapseg::read_scene_motion(path);
        FAIL("read");
    } catch (const mocapseg::Error& e) {
        CHECK(e.file() == path);
        CHECK_THAT(e.what(), Catch::Contains("Assimp cannot read this file") && Catch::Contains("internal check of Assimp failed"));
    }
}
