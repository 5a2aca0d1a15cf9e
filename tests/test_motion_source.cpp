// SPDX-License-Identifier: MIT
// MotionSource and skeleton discovery: which ASF an AMC finds beside it (and the errors when none
// or several fit), the format chosen by extension in any case, and feature rows that are exactly
// what the reader and the feature extractor give on their own, at the file's rate or an override.
#include "cli_run.hpp"
#include "motion_rows.hpp"
#include "test_support.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/features/extractor.hpp>
#include <mocapseg/features/motion_source.hpp>
#include <mocapseg/io/amc.hpp>
#include <mocapseg/io/asf.hpp>
#include <mocapseg/io/motion_format.hpp>

#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using Catch::Contains;
using test_support::all_rows;
using test_support::sample_data;

fs::path scratch(const std::string& name) { return cli_run::scratch("motion-source-" + name); }

void touch(const fs::path& path) { std::ofstream(path) << "\n"; }

}  // namespace

TEST_CASE("find_skeleton takes SS.asf beside SS_TT.amc, else the only .asf in the folder") {
    const fs::path dir = scratch("subject");
    touch(dir / "86.asf");
    touch(dir / "other.asf");
    CHECK(mocapseg::find_skeleton((dir / "86_01.amc").string()) == (dir / "86.asf").string());

    const fs::path lone = scratch("lone");
    touch(lone / "skeleton.asf");
    touch(lone / "notes.txt");
    CHECK(mocapseg::find_skeleton((lone / "take.amc").string()) == (lone / "skeleton.asf").string());
    touch(lone / "UPPER.ASF");   // the extension is compared in any case: now there are two
    CHECK_THROWS_WITH(mocapseg::find_skeleton((lone / "take.amc").string()),
                      Contains("several .asf files") && Contains("take.asf") && Contains("option 'asf'"));

    const fs::path none = scratch("none");
    CHECK_THROWS_WITH(mocapseg::find_skeleton((none / "12_03.amc").string()),
                      Contains("12_03.amc: no skeleton found") && Contains("12.asf") && Contains("option 'asf'"));
}

TEST_CASE("motion_format decides by extension in any case") {
    CHECK(mocapseg::motion_format("a/86_01.amc") == mocapseg::MotionFormat::amc);
    CHECK(mocapseg::motion_format("SAMPLE.Amc") == mocapseg::MotionFormat::amc);
    CHECK(mocapseg::motion_format("take.BVH") == mocapseg::MotionFormat::bvh);
    CHECK_FALSE(mocapseg::motion_format("take.json"));
    CHECK_FALSE(mocapseg::motion_format("amc"));
    CHECK_THROWS_WITH(mocapseg::MotionSource("take.json"), Contains("take.json: unknown motion file type '.json'"));
}

TEST_CASE("an AMC source delivers the reader's frames turned into features, at 120 fps") {
    mocapseg::MotionSource source(sample_data("sample.amc"));
    CHECK(source.dimension() == 56);
    CHECK(source.fps() == 120.0);
    CHECK(source.max_frames() >= 3600);
    const Eigen::MatrixXd rows = all_rows(source);

    // The same through the reader and the extractor on their own.
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(sample_data("sample.asf"));
    const mocapseg::AmcMotion motion = mocapseg::read_amc(sample_data("sample.amc"), skeleton);
    const auto extractor = mocapseg::FeatureExtractor::for_amc(skeleton, motion.bones_present, motion.degrees);
    REQUIRE(rows.rows() == 3600);
    CHECK(rows == extractor.extract_all(motion.values));
    for (Eigen::Index j = 0; j < 14; ++j) CHECK(rows.middleCols(4 * j, 4).rowwise().norm().isOnes(1e-12));
}

TEST_CASE("a source found under another name, with another rate and fewer joints") {
    const fs::path dir = scratch("renamed");
    fs::copy_file(sample_data("sample.amc"), dir / "TAKE.AMC");
    fs::copy_file(sample_data("sample.asf"), dir / "body.asf");
    mocapseg::InputOptions input;
    input.fps = 60.0;
    input.joints = {"rhumerus", "lfemur"};
    mocapseg::MotionSource source((dir / "TAKE.AMC").string(), input);
    CHECK(source.fps() == 60.0);
    CHECK(source.dimension() == 8);
    const Eigen::MatrixXd rows = all_rows(source);
    mocapseg::MotionSource full(sample_data("sample.amc"));
    const Eigen::MatrixXd all = all_rows(full);
    // rhumerus and lfemur are joints 7 and 13 (0-based 6 and 12) of the paper's list.
    CHECK(rows.leftCols(4) == all.middleCols(4 * 6, 4));
    CHECK(rows.rightCols(4) == all.middleCols(4 * 12, 4));

    input.joints = {"rhumerus", "no_such_bone"};
    CHECK_THROWS_WITH(mocapseg::MotionSource((dir / "TAKE.AMC").string(), input), Contains("no_such_bone"));
}

TEST_CASE("a BVH source takes its rate from Frame Time and its joints from the built-in map") {
    mocapseg::MotionSource source(test_support::test_data("cgspeed.bvh"));
    CHECK(source.fps() == 120.0);   // Frame Time 0.008333 is within 1e-6 s of 1/120 (bvh_frame_rate)
    CHECK(source.dimension() == 56);
    CHECK(source.max_frames() == 1);
    CHECK(all_rows(source).rows() == 1);
}
