// SPDX-License-Identifier: MIT
#include "test_support.hpp"

#include "mocapseg/features/joint_map.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/error.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

using mocapseg::BvhChannel;
using test_support::test_data;

namespace {

using Channels = std::vector<BvhChannel>;
constexpr BvhChannel Xp = BvhChannel::Xposition, Yp = BvhChannel::Yposition, Zp = BvhChannel::Zposition;
constexpr BvhChannel Xr = BvhChannel::Xrotation, Yr = BvhChannel::Yrotation, Zr = BvhChannel::Zrotation;

// The motion of tests/data/tiny.bvh, written out by hand.
const std::vector<std::vector<double>> tiny_values{
    {1, 2, 3, 10, 20, 30, -1.5, 0, 90, 4, 5, 6, 7, 8, 9},
    {-1, -2, -3, 1e-3, 2.5, -0.25, 0, 0, 0, 45, -45, 180, 0.5, 1.5, 2.5},
    {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, -90},
};

void check_tiny_hierarchy(const mocapseg::BvhHierarchy& h) {
    REQUIRE(h.joints.size() == 4);
    REQUIRE(h.channel_count == 15);

    CHECK(h.joints[0].name == "Hips");
    CHECK(h.joints[0].parent == -1);
    CHECK(h.joints[0].offset.isApprox(Eigen::Vector3d(0, 0, 0)));
    CHECK(h.joints[0].channels == Channels{Xp, Yp, Zp, Zr, Xr, Yr});
    CHECK(h.joints[0].first_channel == 0);

    CHECK(h.joints[1].name == "Spine");
    CHECK(h.joints[1].parent == 0);
    CHECK(h.joints[1].offset == Eigen::Vector3d(0.0, 5.5, -1.25));
    CHECK(h.joints[1].channels == Channels{Zr, Xr, Yr});
    CHECK(h.joints[1].first_channel == 6);

    CHECK(h.joints[2].name == "Head");
    CHECK(h.joints[2].parent == 1);
    CHECK(h.joints[2].offset == Eigen::Vector3d(0, 3, 0));
    CHECK(h.joints[2].channels == Channels{Xr, Yr, Zr});
    CHECK(h.joints[2].first_channel == 9);

    // After an End Site and a blank line, with '{' on the JOINT line.
    CHECK(h.joints[3].name == "LeftLeg");
    CHECK(h.joints[3].parent == 0);
    CHECK(h.joints[3].offset == Eigen::Vector3d(2, -1, 0));
    CHECK(h.joints[3].channels == Channels{Yr, Zr, Xr});
    CHECK(h.joints[3].first_channel == 12);

    CHECK(h.find("Head") == 2);
    CHECK(h.find("LeftLeg") == 3);
    CHECK(h.find("End Site") == -1);
    CHECK(h.find("Site") == -1);
    CHECK(h.find("head") == -1);
}

void check_tiny_motion(const std::string& path) {
    const mocapseg::BvhMotion motion = mocapseg::read_bvh(path);
    check_tiny_hierarchy(motion.hierarchy);
    CHECK(motion.frame_time == 0.0083333);
    REQUIRE(motion.values.rows() == 3);
    REQUIRE(motion.values.cols() == 15);
    for (int f = 0; f < 3; ++f)
        for (int c = 0; c < 15; ++c) {
            INFO("frame " << f << " channel " << c);
            CHECK(motion.values(f, c) == tiny_values[static_cast<std::size_t>(f)][static_cast<std::size_t>(c)]);
        }
}

std::string temp_path(const std::string& name) {
    return (std::filesystem::temp_directory_path() / ("mocapseg-test-bvh-" + name)).string();
}

// A root with 6 channels and `joints` children with 3 each; value (f, c) = (f % 1000) + c / 8 - 4, which
// prints exactly with 3 decimals and parses back exactly.
double generated_value(long frame, int channel) { return static_cast<double>(frame % 1000) + channel % 64 / 8.0 - 4.0; }

void write_generated_bvh(const std::string& path, int joints, long frames) {
    std::FILE* out = std::fopen(path.c_str(), "wb");
    REQUIRE(out != nullptr);
    std::fprintf(out, "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n");
    for (int j = 0; j < joints; ++j)
        std::fprintf(out, "\tJOINT J%d\n\t{\n\t\tOFFSET 1 0 0\n\t\tCHANNELS 3 Zrotation Yrotation Xrotation\n"
                          "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 1 0\n\t\t}\n\t}\n", j);
    std::fprintf(out, "}\nMOTION\nFrames: %ld\nFrame Time: 0.01\n", frames);
    const int channels = 6 + 3 * joints;
    for (long f = 0; f < frames; ++f) {
        for (int c = 0; c < channels; ++c) std::fprintf(out, c == 0 ? "%.3f" : " %.3f", generated_value(f, c));
        std::fprintf(out, "\r\n");
    }
    std::fclose(out);
}

void check_generated_bvh(const std::string& path, int joints, long frames) {
    mocapseg::BvhReader reader(path);
    const int channels = 6 + 3 * joints;
    REQUIRE(reader.hierarchy().channel_count == channels);
    REQUIRE(reader.hierarchy().joints.size() == static_cast<std::size_t>(joints + 1));
    REQUIRE(reader.hierarchy().joints.back().first_channel == channels - 3);
    std::vector<double> values;
    long frame = 0;
    long wrong = 0;
    while (reader.next(values)) {
        REQUIRE(values.size() == static_cast<std::size_t>(channels));
        for (int c = 0; c < channels; ++c)
            if (values[static_cast<std::size_t>(c)] != generated_value(frame, c)) ++wrong;
        ++frame;
    }
    CHECK(frame == frames);
    CHECK(wrong == 0);
}

}  // namespace

TEST_CASE("tiny BVH: hierarchy, channel layout, frame time and values") {
    check_tiny_motion(test_data("tiny.bvh"));
}

TEST_CASE("tiny BVH with CRLF line endings reads the same") {
    check_tiny_motion(test_data("tiny_crlf.bvh"));
}

TEST_CASE("BvhReader says where each frame and the Frames count lie in the input") {
    const std::string header = "\xEF\xBB\xBFHIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n\tCHANNELS 3 Xposition Yposition Zposition\n"
                               "\tEnd Site\n\t{\n\t\tOFFSET 0 1 0\n\t}\n}\nMOTION\nFrames:   2\r\nFrame Time: 0.5\n\n";
    const std::string frame1 = "1 2 3\n\n  \n";   // blank lines after a frame are its own
    const std::string frame2 = "4 5 6";              // no final newline
    std::istringstream in(header + frame1 + frame2);
    mocapseg::BvhReader reader(in, "made.bvh");
    const std::size_t count_at = header.find("Frames:   ") + 10;
    CHECK(reader.frame_count_span() == std::pair<std::uintmax_t, std::size_t>{count_at, 1});
    CHECK(header.substr(count_at, 1) == "2");
    std::vector<double> values;
    std::vector<std::uintmax_t> offsets;
    while (reader.next(values)) offsets.push_back(reader.frame_offset());
    CHECK(offsets == std::vector<std::uintmax_t>{header.size(), header.size() + frame1.size()});
}

TEST_CASE("BvhReader streams the same frames read_bvh loads") {
    mocapseg::BvhReader reader(test_data("tiny.bvh"));
    CHECK(reader.frame_count() == 3);
    CHECK(reader.frame_time() == 0.0083333);
    CHECK(reader.path() == test_data("tiny.bvh"));
    check_tiny_hierarchy(reader.hierarchy());

    const mocapseg::BvhMotion motion = mocapseg::read_bvh(test_data("tiny.bvh"));
    std::vector<double> values;
    Eigen::Index frame = 0;
    while (reader.next(values)) {
        REQUIRE(frame < motion.values.rows());
        REQUIRE(values.size() == 15);
        CHECK(Eigen::Map<const Eigen::RowVectorXd>(values.data(), 15) == motion.values.row(frame));
        ++frame;
    }
    CHECK(frame == 3);
    CHECK_FALSE(reader.next(values));  // stays at the end

    mocapseg::BvhReader moved = std::move(reader);
    CHECK(moved.frame_count() == 3);
}

TEST_CASE("the minimal BVH the bad-input files are made from is valid") {
    const mocapseg::BvhMotion motion = mocapseg::read_bvh(test_data("minimal.bvh"));
    REQUIRE(motion.hierarchy.joints.size() == 1);
    CHECK(motion.hierarchy.joints[0].channels == Channels{Xp, Yp, Zr});
    CHECK(motion.frame_time == 0.1);
    Eigen::MatrixXd expected(2, 3);
    expected << 1, 2, 3, 4, 5, 6;
    CHECK(motion.values == expected);
}

TEST_CASE("a file of several megabytes streams through buffer refills with exact values") {
    const std::string path = temp_path("large.bvh");
    write_generated_bvh(path, 31, 20000);  // 99 channels, about 14 MB
    REQUIRE(std::filesystem::file_size(path) > 4u << 20);
    check_generated_bvh(path, 31, 20000);
    std::filesystem::remove(path);
}

TEST_CASE("a motion line longer than the read buffer is read whole") {
    const std::string path = temp_path("wide.bvh");
    write_generated_bvh(path, 60000, 2);  // 180006 values of 7-8 characters per line, > 1 MiB
    REQUIRE(std::filesystem::file_size(path) > 3u << 20);
    check_generated_bvh(path, 60000, 2);
    std::filesystem::remove(path);
}

TEST_CASE("CMU cgspeed joint names get the built-in map") {
    const mocapseg::BvhReader reader(test_data("cgspeed.bvh"));
    const mocapseg::BvhJointMap map = mocapseg::builtin_bvh_joint_map(reader.hierarchy(), "cgspeed.bvh");
    const mocapseg::BvhJointMap expected{
        {"lowerback", "LowerBack"}, {"upperback", "Spine"},     {"thorax", "Spine1"},      {"lowerneck", "Neck"},
        {"upperneck", "Neck1"},     {"head", "Head"},           {"rhumerus", "RightArm"},  {"rradius", "RightForeArm"},
        {"lhumerus", "LeftArm"},    {"lradius", "LeftForeArm"}, {"rfemur", "RightUpLeg"},  {"rtibia", "RightLeg"},
        {"lfemur", "LeftUpLeg"},    {"ltibia", "LeftLeg"}};
    CHECK(map == expected);
    CHECK(reader.hierarchy().channel_count == 60);
    CHECK(reader.hierarchy().joints[static_cast<std::size_t>(reader.hierarchy().find("Neck1"))].parent ==
          reader.hierarchy().find("Neck"));
}

TEST_CASE("a BVH keeping the ASF bone names gets the identity map") {
    const mocapseg::BvhReader reader(test_data("asf_names.bvh"));
    const mocapseg::BvhJointMap map = mocapseg::builtin_bvh_joint_map(reader.hierarchy(), "asf_names.bvh");
    REQUIRE(map.size() == 14);
    for (const char* joint : {"lowerback", "upperback", "thorax", "lowerneck", "upperneck", "head", "rhumerus",
                              "rradius", "lhumerus", "lradius", "rfemur", "rtibia", "lfemur", "ltibia"}) {
        INFO(joint);
        REQUIRE(map.count(joint) == 1);
        CHECK(map.at(joint) == joint);
    }
}

TEST_CASE("no built-in map fits: the error names the missing joints and option joint_map") {
    const mocapseg::BvhReader reader(test_data("tiny.bvh"));
    // tiny.bvh has Spine and Head of the cgspeed names, so that rig is the closest.
    REQUIRE_THROWS_WITH(mocapseg::builtin_bvh_joint_map(reader.hierarchy(), "tiny.bvh"),
                        Catch::StartsWith("tiny.bvh: ") &&
                            Catch::Contains("needs joints not found: LowerBack, Spine1, Neck, Neck1, RightArm, RightForeArm") &&
                            Catch::Contains("this file's joints are Hips, Spine, Head, LeftLeg;") &&
                            Catch::Contains("option 'joint_map'"));
}

TEST_CASE("a user joint map file with comments, blank lines and tabs") {
    const mocapseg::BvhJointMap map = mocapseg::read_bvh_joint_map(test_data("user.map"));
    const mocapseg::BvhJointMap expected{{"lowerback", "Spine"}, {"head", "Head"}, {"lfemur", "LeftLeg"}};
    CHECK(map == expected);
}

TEST_CASE("bad joint map files name the file and line") {
    using Catch::Contains;
    CHECK_THROWS_AS(mocapseg::read_bvh_joint_map(test_data("no_such.map")), mocapseg::Error);
    CHECK_THROWS_WITH(mocapseg::read_bvh_joint_map(test_data("no_such.map")), Contains("no_such.map"));
    CHECK_THROWS_WITH(mocapseg::read_bvh_joint_map(test_data("bad_map_arity.map")),
                      Contains("bad_map_arity.map:3:") && Contains("found 1 names"));
    CHECK_THROWS_WITH(mocapseg::read_bvh_joint_map(test_data("bad_map_unknown.map")),
                      Contains("bad_map_unknown.map:2:") && Contains("'elbow'"));
    CHECK_THROWS_WITH(mocapseg::read_bvh_joint_map(test_data("bad_map_duplicate.map")),
                      Contains("bad_map_duplicate.map:4:") && Contains("'lowerback' is mapped twice"));
    CHECK_THROWS_WITH(mocapseg::read_bvh_joint_map(test_data("bad_map_empty.map")),
                      Contains("bad_map_empty.map: ") && Contains("no 'feature_joint bvh_joint' lines"));
}

// Each bad file is minimal.bvh with one defect; read_bvh must reject it at the defect's line.
#define REQUIRE_BVH_ERROR(file, location, text)                                                     \
    do {                                                                                          \
        REQUIRE_THROWS_AS(mocapseg::read_bvh(test_data(file)), mocapseg::Error);                 \
        REQUIRE_THROWS_WITH(mocapseg::read_bvh(test_data(file)),                                  \
                            Catch::Contains(location) && Catch::Contains(text));                  \
    } while (false)

TEST_CASE("bad BVH: missing file") {
    REQUIRE_BVH_ERROR("no_such.bvh", "no_such.bvh: cannot open file", "No such file");
}

TEST_CASE("bad BVH: empty file") { REQUIRE_BVH_ERROR("empty.bvh", "empty.bvh: empty file", "HIERARCHY"); }

TEST_CASE("bad BVH: no HIERARCHY") {
    REQUIRE_BVH_ERROR("bad_no_hierarchy.bvh", "bad_no_hierarchy.bvh:1:", "expected HIERARCHY");
}

TEST_CASE("bad BVH: no MOTION") {
    REQUIRE_BVH_ERROR("bad_no_motion.bvh", "bad_no_motion.bvh:10:", "expected MOTION");
}

TEST_CASE("bad BVH: unbalanced braces") {
    REQUIRE_BVH_ERROR("bad_unclosed.bvh", "bad_unclosed.bvh:10:", "unbalanced braces: MOTION inside joint 'Hips'");
    REQUIRE_BVH_ERROR("bad_eof_in_joint.bvh", "bad_eof_in_joint.bvh:9:", "unbalanced braces: the file ends inside");
    REQUIRE_BVH_ERROR("bad_extra_brace.bvh", "bad_extra_brace.bvh:11:", "unbalanced braces: '}' without");
}

TEST_CASE("bad BVH: OFFSET without 3 numbers") {
    REQUIRE_BVH_ERROR("bad_offset.bvh", "bad_offset.bvh:4:", "expected 3 numbers after OFFSET, found 2");
}

TEST_CASE("bad BVH: unknown channel name") {
    REQUIRE_BVH_ERROR("bad_channel_name.bvh", "bad_channel_name.bvh:5:", "unknown channel 'Wrotation'");
}

TEST_CASE("bad BVH: CHANNELS count differs from the names given") {
    REQUIRE_BVH_ERROR("bad_channel_count.bvh", "bad_channel_count.bvh:5:", "declares 3 channels but lists 2");
}

TEST_CASE("bad BVH: missing Frames") {
    REQUIRE_BVH_ERROR("bad_no_frames.bvh", "bad_no_frames.bvh:12:", "expected 'Frames: N'");
}

TEST_CASE("bad BVH: invalid Frames") {
    REQUIRE_BVH_ERROR("bad_frames_value.bvh", "bad_frames_value.bvh:12:", "frame count > 0");
    REQUIRE_BVH_ERROR("bad_frames_zero.bvh", "bad_frames_zero.bvh:12:", "found '0'");
}

TEST_CASE("bad BVH: missing Frame Time") {
    REQUIRE_BVH_ERROR("bad_no_frame_time.bvh", "bad_no_frame_time.bvh:13:", "expected 'Frame Time: T'");
}

TEST_CASE("bad BVH: Frame Time not > 0") {
    REQUIRE_BVH_ERROR("bad_frame_time_zero.bvh", "bad_frame_time_zero.bvh:13:", "seconds per frame > 0");
}

TEST_CASE("bad BVH: motion line with fewer values than channels") {
    REQUIRE_BVH_ERROR("bad_few_values.bvh", "bad_few_values.bvh:15:", "channel count mismatch: the motion line has 2 values, expected 3");
}

TEST_CASE("bad BVH: motion line with more values than channels") {
    REQUIRE_BVH_ERROR("bad_many_values.bvh", "bad_many_values.bvh:14:", "has 4 values, expected 3");
}

TEST_CASE("bad BVH: NaN and infinite values") {
    REQUIRE_BVH_ERROR("bad_nan.bvh", "bad_nan.bvh:15:", "expected a finite number, found 'nan' (value 2");
    REQUIRE_BVH_ERROR("bad_inf.bvh", "bad_inf.bvh:14:", "expected a finite number, found 'inf' (value 1");
}

TEST_CASE("bad BVH: non-numeric value") {
    REQUIRE_BVH_ERROR("bad_non_numeric.bvh", "bad_non_numeric.bvh:14:", "expected a number, found '2x'");
}

TEST_CASE("bad BVH: fewer motion lines than Frames declares") {
    REQUIRE_BVH_ERROR("bad_truncated.bvh", "bad_truncated.bvh:14:", "truncated: the file ends after 1 of the 2 motion lines");
}

TEST_CASE("bad BVH: more motion lines than Frames declares") {
    REQUIRE_BVH_ERROR("bad_extra_line.bvh", "bad_extra_line.bvh:16:", "more motion lines than the 2 declared");
}

TEST_CASE("streaming stops with the error at the bad line, after the good frames") {
    mocapseg::BvhReader reader(test_data("bad_few_values.bvh"));
    std::vector<double> values;
    REQUIRE(reader.next(values));
    CHECK(values == std::vector<double>{1, 2, 3});
    REQUIRE_THROWS_WITH(reader.next(values), Catch::Contains("bad_few_values.bvh:15:"));
}

TEST_CASE("a Frame Time written to 8 decimals gives the whole rate it rounds, others their inverse") {
    CHECK(mocapseg::bvh_frame_rate(0.00833333) == 120.0);          // 1/120 = 0.0083333333...
    CHECK(mocapseg::bvh_frame_rate(0.0333333) == 30.0);
    CHECK(mocapseg::bvh_frame_rate(0.04) == 25.0);
    CHECK(mocapseg::bvh_frame_rate(0.0083) == Approx(1.0 / 0.0083)); // 120.48 fps: 3.3e-5 s from 1/120
    CHECK(mocapseg::bvh_frame_rate(2.0) == 0.5);                     // slower than 1 fps: no whole rate
    // 4.25 s at frame 511, not 4.249998 s.
    CHECK((511 - 1) / mocapseg::bvh_frame_rate(0.00833333) == 4.25);
}

namespace {

mocapseg::BvhHierarchy hierarchy_of(const std::vector<std::string>& names) {
    mocapseg::BvhHierarchy h;
    for (const std::string& name : names) {
        mocapseg::BvhJoint joint;
        joint.name = name;
        joint.parent = h.joints.empty() ? -1 : 0;
        h.joints.push_back(joint);
    }
    return h;
}

std::vector<std::string> prefixed(const std::string& prefix, const std::vector<std::string>& names) {
    std::vector<std::string> out;
    for (const std::string& name : names) out.push_back(prefix + name);
    return out;
}

const std::vector<std::string> mixamo_bones = {
    "Hips",     "Spine",       "Spine1",    "Spine2",     "Neck",        "Head",      "HeadTop_End",
    "LeftShoulder", "LeftArm", "LeftForeArm", "LeftHand", "RightShoulder", "RightArm", "RightForeArm",
    "RightHand", "LeftUpLeg",  "LeftLeg",   "LeftFoot",   "RightUpLeg",  "RightLeg",  "RightFoot"};

}  // namespace

TEST_CASE("Mixamo rigs map with their mixamorig: prefix, one Neck playing both neck joints") {
    const mocapseg::BvhJointMap map =
        mocapseg::builtin_bvh_joint_map(hierarchy_of(prefixed("mixamorig:", mixamo_bones)), "mixamo.bvh");
    REQUIRE(map.size() == 14);
    CHECK(map.at("lowerback") == "mixamorig:Spine");
    CHECK(map.at("thorax") == "mixamorig:Spine2");
    CHECK(map.at("lowerneck") == "mixamorig:Neck");
    CHECK(map.at("upperneck") == "mixamorig:Neck");
    CHECK(map.at("head") == "mixamorig:Head");          // not HeadTop_End
    CHECK(map.at("rradius") == "mixamorig:RightForeArm");
    CHECK(map.at("ltibia") == "mixamorig:LeftLeg");      // not LeftUpLeg
}

TEST_CASE("HumanIK names match in any case and after a character prefix") {
    std::vector<std::string> bones = mixamo_bones;
    bones.insert(bones.begin() + 5, "Neck1");
    for (std::string& b : bones)
        for (char& c : b) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const mocapseg::BvhJointMap map = mocapseg::builtin_bvh_joint_map(hierarchy_of(prefixed("Character1_", bones)), "hik.bvh");
    CHECK(map.at("lowerneck") == "Character1_NECK");
    CHECK(map.at("upperneck") == "Character1_NECK1");
    CHECK(map.at("rhumerus") == "Character1_RIGHTARM");
}

TEST_CASE("a rig no built-in map fits is named in the error with its own joints") {
    const auto h = hierarchy_of({"pelvis", "abdomen", "chest", "neck", "head", "rShldr", "rForeArm"});
    REQUIRE_THROWS_WITH(mocapseg::builtin_bvh_joint_map(h, "poser.bvh"),
                        Catch::StartsWith("poser.bvh: no built-in BVH joint map fits") &&
                            Catch::Contains("this file's joints are pelvis, abdomen, chest, neck, head, rShldr, rForeArm;"));
}

TEST_CASE("BVH and joint map files may start with a UTF-8 byte order mark") {
    const std::string bvh = temp_path("bom.bvh");
    std::ofstream(bvh, std::ios::binary) << "\xEF\xBB\xBF" << test_support::read_text(test_data("tiny.bvh"));
    const mocapseg::BvhMotion with_bom = mocapseg::read_bvh(bvh);
    const mocapseg::BvhMotion plain = mocapseg::read_bvh(test_data("tiny.bvh"));
    CHECK(with_bom.values == plain.values);
    CHECK(with_bom.hierarchy.joints.size() == plain.hierarchy.joints.size());
    const std::string map = temp_path("bom.map");
    std::ofstream(map, std::ios::binary) << "\xEF\xBB\xBF" << test_support::read_text(test_data("user.map"));
    CHECK(mocapseg::read_bvh_joint_map(map) == mocapseg::read_bvh_joint_map(test_data("user.map")));
    std::remove(bvh.c_str());
    std::remove(map.c_str());
}
