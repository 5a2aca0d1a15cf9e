// SPDX-License-Identifier: MIT
// Motion that is not a local file: a MotionSource over bytes in memory or a std::istream gives
// exactly the rows, bounds and segmentation of the same file, and its errors name the URL given, on
// the line where the fault is; the skeleton rule of find_skeleton() applied to a folder listing.
#include "motion_rows.hpp"
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/features/motion_source.hpp>
#include <mocapseg/io/asf.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <sstream>
#include <streambuf>

namespace {

using Catch::Contains;
using mocapseg::MotionFormat;
using test_support::all_rows;
using test_support::read_text;
using test_support::sample_data;
using test_support::test_data;

mocapseg::InputOptions with_skeleton(const std::string& asf_path) {
    mocapseg::InputOptions input;
    input.skeleton = mocapseg::read_asf(asf_path);
    return input;
}

// A stream that cannot seek, like a pipe or a network response: its size is unknown.
class PipeBuffer : public std::streambuf {
public:
    explicit PipeBuffer(std::string text) : text_(std::move(text)) { setg(text_.data(), text_.data(), text_.data() + text_.size()); }

private:
    std::string text_;
};

}  // namespace

TEST_CASE("an AMC in memory gives the file's rows, bound and segmentation, and names what it was given") {
    const std::string amc = read_text(sample_data("sample.amc"));
    mocapseg::MotionSource file(sample_data("sample.amc"));
    mocapseg::MotionSource memory(amc, "s3://lab/sample.amc", MotionFormat::amc, with_skeleton(sample_data("sample.asf")));
    CHECK(memory.path() == "s3://lab/sample.amc");
    CHECK(memory.fps() == 120.0);
    CHECK(memory.max_frames() == file.max_frames());   // bounded by the same size
    CHECK(all_rows(memory) == all_rows(file));

    mocapseg::MotionSource again(amc, "s3://lab/sample.amc", MotionFormat::amc, with_skeleton(sample_data("sample.asf")));
    const mocapseg::Segmentation from_memory = mocapseg::segment_source(again, mocapseg::Options{});
    const mocapseg::Segmentation from_file = mocapseg::segment_file(sample_data("sample.amc"), mocapseg::Options{});
    REQUIRE(from_memory.cuts.size() == from_file.cuts.size());
    for (std::size_t i = 0; i < from_file.cuts.size(); ++i) CHECK(from_memory.cuts[i].frame == from_file.cuts[i].frame);
}

TEST_CASE("a stream that cannot seek is read all the same, with no size to bound an AMC by") {
    PipeBuffer pipe(read_text(sample_data("sample.amc")));
    std::istream in(&pipe);
    mocapseg::MotionSource source(in, "<stdin>", MotionFormat::amc, [] {
        mocapseg::InputOptions input;
        input.asf = sample_data("sample.asf");   // a skeleton file named by path works as well
        return input;
    }());
    CHECK(source.max_frames() == 0);
    CHECK(all_rows(source).rows() == 3600);
}

TEST_CASE("a BVH from a std::istream gives the file's rows") {
    std::istringstream in(read_text(test_data("cgspeed.bvh")));
    mocapseg::MotionSource stream(in, "https://example.org/cgspeed.bvh", MotionFormat::bvh);
    mocapseg::MotionSource file(test_data("cgspeed.bvh"));
    CHECK(stream.fps() == 120.0);
    CHECK(stream.max_frames() == 1);   // the declared Frames: 1, the file as large as its name says
    CHECK(all_rows(stream) == all_rows(file));
}

TEST_CASE("errors in bytes name the URL and the line") {
    std::string amc = read_text(sample_data("sample.amc"));
    // Line 5 is the first frame's root line; give it a word where a number belongs.
    const std::size_t line5 = amc.find("root 0.0004");
    REQUIRE(line5 != std::string::npos);
    amc.replace(line5 + 5, 6, "walk!!");
    CHECK_THROWS_WITH(mocapseg::MotionSource(amc, "memory://archive/86_01.amc", MotionFormat::amc,
                                             with_skeleton(sample_data("sample.asf"))),
                      Contains("memory://archive/86_01.amc:5: ") && Contains("walk!!"));

    const std::string bvh = read_text(test_data("cgspeed.bvh"));
    const std::string truncated = bvh.substr(0, bvh.find("Frames:"));
    CHECK_THROWS_WITH(mocapseg::MotionSource(truncated, "s3://lab/cut.bvh", MotionFormat::bvh), Contains("s3://lab/cut.bvh"));

    const std::string binary("HIERARCHY\nROOT Hips\n\0\0\0", 23);
    CHECK_THROWS_WITH(mocapseg::MotionSource(binary, "s3://lab/binary.bvh", MotionFormat::bvh),
                      Contains("s3://lab/binary.bvh:3: expected text, found a NUL byte"));
}

TEST_CASE("an AMC from bytes needs its skeleton given, once") {
    const std::string amc = read_text(sample_data("sample.amc"));
    CHECK_THROWS_WITH(mocapseg::MotionSource(amc, "s3://lab/take.amc", MotionFormat::amc),
                      Contains("s3://lab/take.amc: ") && Contains("option 'asf'"));
    mocapseg::InputOptions both = with_skeleton(sample_data("sample.asf"));
    both.asf = sample_data("sample.asf");
    CHECK_THROWS_AS(mocapseg::MotionSource(amc, "s3://lab/take.amc", MotionFormat::amc, both), mocapseg::OptionError);
}

TEST_CASE("an ASF in memory is the file's skeleton, its errors named as given") {
    const mocapseg::Skeleton file = mocapseg::read_asf(sample_data("sample.asf"));
    const mocapseg::Skeleton memory = mocapseg::parse_asf(std::string_view(read_text(sample_data("sample.asf"))), "s3://lab/sample.asf");
    REQUIRE(memory.bones.size() == file.bones.size());
    for (std::size_t b = 0; b < file.bones.size(); ++b) {
        CHECK(memory.bones[b].name == file.bones[b].name);
        CHECK(memory.bones[b].dofs == file.bones[b].dofs);
    }
    CHECK_THROWS_WITH(mocapseg::parse_asf(std::string_view(":version 1.10\n:units\n  mass x\n"), "s3://lab/bad.asf"),
                      Contains("s3://lab/bad.asf:3"));
}

TEST_CASE("choose_skeleton applies find_skeleton's rule to a folder listing, URLs included") {
    using mocapseg::choose_skeleton;
    CHECK(choose_skeleton("memory://archive/86_02.amc", {"86_01.amc", "86.asf", "other.asf"}) == "memory://archive/86.asf");
    CHECK(choose_skeleton("s3://lab/x/take.amc", {"take.amc", "s3://lab/x/Skeleton.ASF"}) == "s3://lab/x/Skeleton.ASF");
    CHECK_THROWS_WITH(choose_skeleton("memory://archive/12_03.amc", {"12_03.amc"}),
                      Contains("memory://archive/12_03.amc: no skeleton found: expected memory://archive/12.asf") &&
                          Contains("option 'asf'"));
    CHECK_THROWS_WITH(choose_skeleton("take.amc", {"a.asf", "b.asf"}), Contains("several .asf files") && Contains("take.asf"));
}
