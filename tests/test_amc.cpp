// SPDX-License-Identifier: MIT
// Tests of the streaming AMC reader: a hand-written motion checked value by value, line endings,
// chunk boundaries, every malformed-input error with its file:line, and the real CMU trial 86_01.
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/error.hpp"
#include "test_support.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

using mocapseg::AmcFrame;
using mocapseg::AmcMotion;
using mocapseg::AmcReader;
using mocapseg::Skeleton;

namespace {

/// A folder of this test process, removed with everything in it when the process ends.
const std::filesystem::path& temp_folder() {
    struct Folder {
        std::filesystem::path path = std::filesystem::temp_directory_path() /
                                     ("mocapseg-test-amc-" + std::to_string(::getpid()));
        Folder() { std::filesystem::create_directories(path); }
        ~Folder() {
            std::error_code ignored;
            std::filesystem::remove_all(path, ignored);
        }
    };
    static const Folder folder;
    return folder.path;
}

/// Writes `text` to a file called `name` in temp_folder() and returns its path.
std::string write_temp(const std::string& name, const std::string& text) {
    const std::string path = (temp_folder() / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
}

const Skeleton& tiny_skeleton() {
    static const Skeleton skeleton = mocapseg::read_asf(test_support::test_data("tiny.asf"));
    return skeleton;
}

// tiny.asf bones: root (6 dofs), hip (0), femur (3), tibia (1), spine (2).
const std::vector<int> tiny_offsets = {0, 6, 6, 9, 10, 12};

// A valid motion for tiny.asf; the error tests below each break one numbered line of it.
const std::vector<std::string> base_lines = {
    ":FULLY-SPECIFIED",     // 1
    ":DEGREES",             // 2
    "1",                    // 3
    "root 1 2 3 10 20 30",  // 4
    "femur 1 2 3",          // 5
    "tibia 4",              // 6
    "spine 5 6",            // 7
    "2",                    // 8
    "root 1 2 3 10 20 30",  // 9
    "femur 1 2 3",          // 10
    "tibia 4",              // 11
    "spine 5 6",            // 12
    "3",                    // 13
    "root 1 2 3 10 20 30",  // 14
    "femur 1 2 3",          // 15
    "tibia 4",              // 16
    "spine 5 6",            // 17
};

/// The base motion with its 1-based line `number` replaced by `replacement`.
std::string base_with(std::size_t number, const std::string& replacement) {
    return test_support::with_line(base_lines, number, replacement);
}

/// The first `count` lines of the base motion.
std::string base_head(std::size_t count) { return test_support::first_lines(base_lines, count); }

AmcMotion read_text_as_amc(const std::string& name, const std::string& text) {
    return mocapseg::read_amc(write_temp(name, text), tiny_skeleton());
}

void require_same(const AmcMotion& a, const AmcMotion& b) {
    REQUIRE(a.frame_numbers == b.frame_numbers);
    REQUIRE(a.offsets == b.offsets);
    REQUIRE(a.bones_present == b.bones_present);
    REQUIRE(a.degrees == b.degrees);
    REQUIRE(a.values.rows() == b.values.rows());
    REQUIRE(a.values.cols() == b.values.cols());
    REQUIRE(a.values == b.values);
}

}  // namespace

TEST_CASE("tiny.amc: frames, offsets and values") {
    const AmcMotion m = mocapseg::read_amc(test_support::test_data("tiny.amc"), tiny_skeleton());
    CHECK(m.degrees);
    CHECK(m.frame_numbers == std::vector<long>{7, 8, 9});
    CHECK(m.offsets == tiny_offsets);
    CHECK(m.bones_present == std::vector<int>{0, 2, 3, 4});  // hip has no line
    REQUIRE(m.values.rows() == 3);
    REQUIRE(m.values.cols() == 12);
    Eigen::MatrixXd expected(3, 12);
    //           root                         femur                      tibia            spine
    expected << 1, 2, 3, 10, 20, 30,          -34.8715, -13.608, -82.0038, 40.5,            1e-3, -2,
                1.5, 2, 3, 11, 21, 31,        1, 2, 3,                   41,              0, -0.25,
                0, 0, 0, 0, 0, 0,             4, 5, 6,                   -1.39149e-15,    7, 8;
    CHECK(m.values == expected);
}

TEST_CASE("AmcReader delivers tiny.amc one frame at a time") {
    const Skeleton& skeleton = tiny_skeleton();
    AmcReader reader(test_support::test_data("tiny.amc"), skeleton);
    CHECK(reader.degrees());
    CHECK(reader.path() == test_support::test_data("tiny.amc"));
    CHECK(reader.bones_present().empty());  // not known before the first frame

    AmcFrame frame;
    REQUIRE(reader.next(frame));
    CHECK(frame.number == 7);
    CHECK(frame.offsets == tiny_offsets);
    CHECK(frame.values.size() == 12);
    CHECK(reader.bones_present() == std::vector<int>{0, 2, 3, 4});
    const double* femur = frame.bone(skeleton.find("femur"));
    CHECK(femur[0] == -34.8715);
    CHECK(femur[1] == -13.608);
    CHECK(femur[2] == -82.0038);
    CHECK(frame.bone(skeleton.find("spine"))[0] == 1e-3);

    REQUIRE(reader.next(frame));  // this frame lists its bones in another order
    CHECK(frame.number == 8);
    CHECK(frame.bone(skeleton.find("root"))[0] == 1.5);
    CHECK(frame.bone(skeleton.find("femur"))[2] == 3);
    CHECK(frame.bone(skeleton.find("tibia"))[0] == 41);
    CHECK(frame.bone(skeleton.find("spine"))[1] == -0.25);

    AmcReader moved(std::move(reader));
    REQUIRE(moved.next(frame));
    CHECK(frame.number == 9);
    CHECK(frame.bone(skeleton.find("tibia"))[0] == -1.39149e-15);
    CHECK_FALSE(moved.next(frame));
    CHECK_FALSE(moved.next(frame));
}

TEST_CASE("AmcReader says where each frame starts in the input, a byte order mark and CRLF counted") {
    const std::string header = "\xEF\xBB\xBF# made by hand\r\n:FULLY-SPECIFIED\r\n:DEGREES\r\n\r\n";
    const std::string frame1 = "1\r\nroot 0 0 0 0 0 0\r\nfemur 1 2 3\r\n# a comment\r\n\r\n";
    const std::string frame2 = "  2  \nroot 1 1 1 1 1 1\nfemur 4 5 6\n";
    const std::string frame3 = "3\nroot 2 2 2 2 2 2\nfemur 7 8 9";   // no final newline
    std::istringstream in(header + frame1 + frame2 + frame3);
    AmcReader reader(in, "made.amc", tiny_skeleton());
    AmcFrame frame;
    std::vector<std::uintmax_t> offsets;
    while (reader.next(frame)) offsets.push_back(reader.frame_offset());
    CHECK(offsets == std::vector<std::uintmax_t>{header.size(), header.size() + frame1.size(),
                                                 header.size() + frame1.size() + frame2.size()});
}

TEST_CASE("bones the file leaves out read as zeros, whatever the frame held before") {
    const std::string path = write_temp("no_spine.amc", "1\nroot 1 2 3 10 20 30\nfemur 1 2 3\ntibia 4\n");
    const AmcMotion m = mocapseg::read_amc(path, tiny_skeleton());
    CHECK(m.bones_present == std::vector<int>{0, 2, 3});
    AmcReader reader(path, tiny_skeleton());
    AmcFrame frame;
    frame.values.assign(12, 99.0);
    REQUIRE(reader.next(frame));
    CHECK(frame.values[9] == 4.0);
    CHECK(frame.values[10] == 0.0);
    CHECK(frame.values[11] == 0.0);
    CHECK(m.values(0, 10) == 0.0);
    CHECK(m.values(0, 11) == 0.0);
}

TEST_CASE(":RADIANS sets degrees() to false and leaves the values as written") {
    AmcReader reader(test_support::test_data("tiny_radians.amc"), tiny_skeleton());
    CHECK_FALSE(reader.degrees());
    const AmcMotion radians = mocapseg::read_amc(test_support::test_data("tiny_radians.amc"), tiny_skeleton());
    const AmcMotion degrees = mocapseg::read_amc(test_support::test_data("tiny.amc"), tiny_skeleton());
    CHECK_FALSE(radians.degrees);
    CHECK(radians.values == degrees.values);
}

TEST_CASE("an AMC without :DEGREES or :RADIANS is in its ASF's angle unit") {
    Skeleton radian_skeleton = tiny_skeleton();
    radian_skeleton.degrees = false;   // as `:units angle rad` sets it
    const std::string no_keyword = write_temp("no_unit.amc", ":FULLY-SPECIFIED\n1\nroot 1 2 3 0.1 0.2 0.3\n");
    CHECK_FALSE(AmcReader(no_keyword, radian_skeleton).degrees());
    CHECK(AmcReader(no_keyword, tiny_skeleton()).degrees());
    // The file's own keyword wins over the ASF.
    CHECK(AmcReader(write_temp("says_degrees.amc", ":DEGREES\n1\nroot 1 2 3 10 20 30\n"), radian_skeleton).degrees());
    CHECK_FALSE(AmcReader(test_support::test_data("tiny_radians.amc"), tiny_skeleton()).degrees());
}

TEST_CASE("AMC values may carry a leading plus sign") {
    const AmcMotion m = read_text_as_amc("plus.amc", base_with(15, "femur +17.3866 +2e1 -3"));
    const AmcMotion plain = read_text_as_amc("plain.amc", base_with(15, "femur 17.3866 20 -3"));
    CHECK(m.values == plain.values);
    CHECK(m.values(2, 6) == 17.3866);
}

TEST_CASE("CRLF and LF versions of an AMC file give the same motion") {
    const std::string lf = test_support::read_text(test_support::test_data("tiny.amc"));
    REQUIRE(lf.find('\r') == std::string::npos);
    const AmcMotion from_lf = mocapseg::read_amc(test_support::test_data("tiny.amc"), tiny_skeleton());
    require_same(from_lf, read_text_as_amc("tiny_crlf.amc", test_support::to_crlf(lf)));
    // Without a line ending after the last line, too.
    require_same(from_lf, read_text_as_amc("tiny_no_final_newline.amc", lf.substr(0, lf.size() - 1)));
}

TEST_CASE("values with many digits or exponents are read correctly rounded") {
    // Long mantissas defeat shortcuts in number parsing; the compiler rounds the literals correctly.
    const std::string root = "root 657.2927700900931384 8550906350.267941188 391607679126163740.0 "
                             "232860927.4853509999 1.39149e-015 -7.62852E+016\n";
    const AmcMotion m = read_text_as_amc("digits.amc", "1\n" + root);
    REQUIRE(m.values.cols() == 12);
    CHECK(m.values(0, 0) == 657.2927700900931384);
    CHECK(m.values(0, 1) == 8550906350.267941188);
    CHECK(m.values(0, 2) == 391607679126163740.0);
    CHECK(m.values(0, 3) == 232860927.4853509999);
    CHECK(m.values(0, 4) == 1.39149e-015);
    CHECK(m.values(0, 5) == -7.62852E+016);
}

TEST_CASE("the first frame number may be any number") {
    const std::string text = "100\nroot 1 2 3 4 5 6\n101\nroot 1 2 3 4 5 6\n102\nroot 1 2 3 4 5 6\n";
    CHECK(read_text_as_amc("from_100.amc", text).frame_numbers == std::vector<long>{100, 101, 102});
}

TEST_CASE("a file larger than the read chunk is read exactly, CRLF split across the boundary") {
    // Every value is a multiple of 1/64 printed with 6 decimals, so its text is exact; frame f, dof j
    // holds (f * 37 + j * 11) % 100000 / 64.
    const Skeleton& skeleton = tiny_skeleton();
    auto value = [](long f, int j) { return static_cast<double>((f * 37 + j * 11) % 100000) / 64.0; };
    const std::vector<std::pair<std::string, int>> bones = {{"root", 0}, {"femur", 2}, {"tibia", 3}, {"spine", 4}};
    const std::size_t chunk = std::size_t{1} << 20;  // the reader's chunk size
    std::string text = "# large\r\n:FULLY-SPECIFIED\r\n:DEGREES\r\n";
    const long frames = 30000;
    char number[64];
    for (long f = 1; f <= frames; ++f) {
        if (text.size() > chunk - 300 && text.size() <= chunk - 2) {
            // A comment line whose '\r' is the chunk's last byte and whose '\n' starts the next.
            text += "#" + std::string(chunk - 2 - text.size(), 'x') + "\r\n";
        }
        text += std::to_string(f) + "\r\n";
        for (const auto& [name, bone] : bones) {
            text += name;
            const int first = tiny_offsets[static_cast<std::size_t>(bone)];
            const int last = tiny_offsets[static_cast<std::size_t>(bone) + 1];
            for (int j = first; j < last; ++j) {
                std::snprintf(number, sizeof number, " %.6f", value(f, j));
                text += number;
            }
            text += "\r\n";
        }
    }
    REQUIRE(text.size() > 2 * chunk);
    REQUIRE(text.substr(chunk - 1, 2) == "\r\n");
    const std::string path = write_temp("large.amc", text);

    AmcReader reader(path, skeleton);
    AmcFrame frame;
    long f = 0;
    bool all_equal = true;
    while (reader.next(frame)) {
        ++f;
        all_equal = all_equal && frame.number == f;
        for (const auto& [name, bone] : bones) {
            const auto b = static_cast<std::size_t>(bone);
            for (int j = tiny_offsets[b]; j < tiny_offsets[b + 1]; ++j)
                all_equal = all_equal && frame.values[static_cast<std::size_t>(j)] == value(f, j);
        }
    }
    CHECK(f == frames);
    CHECK(all_equal);

    const AmcMotion motion = mocapseg::read_amc(path, skeleton);
    REQUIRE(motion.values.rows() == frames);
    CHECK(motion.values(frames - 1, 11) == value(frames, 11));
    CHECK(motion.values(0, 0) == value(1, 0));
}

TEST_CASE("the base motion of the error tests is valid") {
    const AmcMotion m = read_text_as_amc("base.amc", base_with(0, ""));
    CHECK(m.frame_numbers == std::vector<long>{1, 2, 3});
    CHECK(m.values(2, 9) == 4);
}

TEST_CASE("AMC values that are not finite numbers are errors naming the file and line") {
    const std::string token =
        GENERATE(as<std::string>{}, "nan", "inf", "-inf", "NaN", "1e999", "2x", "1,5", "+-1", "-+1", "++1", "+", "--1", "0x10");
    REQUIRE_THROWS_WITH(read_text_as_amc("bad_value.amc", base_with(15, "femur 1 " + token + " 3")),
                        Catch::Contains("bad_value.amc:15:") && Catch::Contains("'" + token + "'"));
}

TEST_CASE("AMC errors name the file and line") {
    using Catch::Contains;
    SECTION("missing file") {
        REQUIRE_THROWS_AS(AmcReader("/nonexistent/missing.amc", tiny_skeleton()), mocapseg::Error);
        REQUIRE_THROWS_WITH(AmcReader("/nonexistent/missing.amc", tiny_skeleton()),
                            Contains("/nonexistent/missing.amc"));
    }
    SECTION("empty file") {
        REQUIRE_THROWS_WITH(read_text_as_amc("empty.amc", ""), Contains("empty.amc:1:") && Contains("empty"));
    }
    SECTION("a file with no frames") {
        REQUIRE_THROWS_WITH(read_text_as_amc("no_frames.amc", base_head(2)), Contains("no_frames.amc:2:"));
        REQUIRE_THROWS_WITH(read_text_as_amc("only_comment.amc", "# nothing\n\n"), Contains("only_comment.amc:2:"));
    }
    SECTION("unknown bone") {
        REQUIRE_THROWS_WITH(read_text_as_amc("unknown.amc", base_with(10, "fibula 1 2 3")),
                            Contains("unknown.amc:10:") && Contains("'fibula'"));
        REQUIRE_THROWS_WITH(read_text_as_amc("unknown_first.amc", base_with(5, "fibula 1 2 3")),
                            Contains("unknown_first.amc:5:") && Contains("'fibula'"));
    }
    SECTION("value count differs from the bone's dof count") {
        REQUIRE_THROWS_WITH(read_text_as_amc("many.amc", base_with(11, "tibia 4 5")),
                            Contains("many.amc:11:") && Contains("'tibia'") && Contains("found 2"));
        REQUIRE_THROWS_WITH(read_text_as_amc("few.amc", base_with(10, "femur 1 2")),
                            Contains("few.amc:10:") && Contains("found 2"));
        REQUIRE_THROWS_WITH(read_text_as_amc("none.amc", base_with(4, "root")), Contains("none.amc:4:"));
    }
    SECTION("frame numbers that do not increase by one") {
        REQUIRE_THROWS_WITH(read_text_as_amc("skip.amc", base_with(8, "3")),
                            Contains("skip.amc:8:") && Contains("expected frame number 2, found 3"));
        REQUIRE_THROWS_WITH(read_text_as_amc("repeat.amc", base_with(13, "2")), Contains("repeat.amc:13:"));
        REQUIRE_THROWS_WITH(read_text_as_amc("not_number.amc", base_with(8, "2b")), Contains("not_number.amc:8:"));
    }
    SECTION("a bone missing from a frame") {
        REQUIRE_THROWS_WITH(read_text_as_amc("missing.amc", base_with(11, "")),
                            Contains("missing.amc:8:") && Contains("'tibia'"));
    }
    SECTION("a bone repeated in a frame") {
        REQUIRE_THROWS_WITH(read_text_as_amc("repeated.amc", base_with(11, "femur 1 2 3")),
                            Contains("repeated.amc:11:") && Contains("'femur'"));
        REQUIRE_THROWS_WITH(read_text_as_amc("repeated_first.amc", base_with(6, "femur 1 2 3")),
                            Contains("repeated_first.amc:6:") && Contains("'femur'"));
    }
    SECTION("a bone that the first frame lacks") {
        REQUIRE_THROWS_WITH(read_text_as_amc("extra.amc", base_with(11, "hip")),
                            Contains("extra.amc:11:") && Contains("'hip'"));
    }
    SECTION("a truncated last frame") {
        REQUIRE_THROWS_WITH(read_text_as_amc("truncated.amc", base_head(15)),
                            Contains("truncated.amc:13:") && Contains("line 15") && Contains("'tibia'"));
        REQUIRE_THROWS_WITH(read_text_as_amc("number_only.amc", base_head(13)), Contains("number_only.amc:13:"));
    }
    SECTION("malformed header or a bone line before the first frame number") {
        REQUIRE_THROWS_WITH(read_text_as_amc("header.amc", base_with(2, ":SAMPLES 3")),
                            Contains("header.amc:2:") && Contains("':SAMPLES'"));
        REQUIRE_THROWS_WITH(read_text_as_amc("no_number.amc", base_with(3, "")),
                            Contains("no_number.amc:4:") && Contains("frame number"));
        REQUIRE_THROWS_WITH(read_text_as_amc("empty_first.amc", "1\n2\nroot 1 2 3 10 20 30\n"),
                            Contains("empty_first.amc:1:") && Contains("none"));
    }
    SECTION("CRLF line endings keep the line numbers") {
        REQUIRE_THROWS_WITH(read_text_as_amc("crlf.amc", test_support::to_crlf(base_with(10, "fibula 1 2 3"))),
                            Contains("crlf.amc:10:"));
        REQUIRE_THROWS_WITH(read_text_as_amc("crlf_truncated.amc", test_support::to_crlf(base_head(15))),
                            Contains("crlf_truncated.amc:13:") && Contains("line 15"));
    }
}

TEST_CASE("CMU 86_01.amc with 86.asf") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const Skeleton skeleton = mocapseg::read_asf(test_support::cmu_data("86.asf"));
    const AmcMotion motion = mocapseg::read_amc(test_support::cmu_data("86_01.amc"), skeleton);
    REQUIRE(motion.frame_numbers.size() == 4579);
    CHECK(motion.frame_numbers.front() == 1);
    CHECK(motion.frame_numbers.back() == 4579);
    CHECK(motion.degrees);
    CHECK(motion.bones_present.size() == 29);  // all but lhipjoint and rhipjoint, which have no dofs
    CHECK(std::find(motion.bones_present.begin(), motion.bones_present.end(), skeleton.find("lhipjoint")) ==
          motion.bones_present.end());
    REQUIRE(motion.offsets.size() == 32);
    CHECK(motion.values.cols() == 62);

    const int rhumerus = motion.offsets[static_cast<std::size_t>(skeleton.find("rhumerus"))];
    CHECK(motion.values(0, rhumerus) == -34.8715);
    CHECK(motion.values(0, rhumerus + 1) == -13.608);
    CHECK(motion.values(0, rhumerus + 2) == -82.0038);
    // The root's first values as printed: "root 17.3866 18.0959 0.17894 -88.1261 -87.8338 101.641".
    CHECK(motion.values(0, 0) == 17.3866);
    CHECK(motion.values(0, 5) == 101.641);
    // And the last line of the file: "ltoes -17.8024".
    CHECK(motion.values(4578, motion.offsets[static_cast<std::size_t>(skeleton.find("ltoes"))]) == -17.8024);

    SECTION("streaming and read_amc agree") {
        AmcReader reader(test_support::cmu_data("86_01.amc"), skeleton);
        AmcFrame frame;
        Eigen::Index row = 0;
        bool all_equal = true;
        while (reader.next(frame)) {
            REQUIRE(row < motion.values.rows());
            all_equal = all_equal && frame.number == motion.frame_numbers[static_cast<std::size_t>(row)] &&
                        Eigen::Map<const Eigen::RowVectorXd>(frame.values.data(), 62) == motion.values.row(row);
            ++row;
        }
        CHECK(row == 4579);
        CHECK(all_equal);
        CHECK(reader.bones_present() == motion.bones_present);
    }
}

TEST_CASE("CMU 86_09.amc has 4794 frames") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const Skeleton skeleton = mocapseg::read_asf(test_support::cmu_data("86.asf"));
    AmcReader reader(test_support::cmu_data("86_09.amc"), skeleton);
    AmcFrame frame;
    long frames = 0;
    while (reader.next(frame)) ++frames;
    CHECK(frames == 4794);
    CHECK(frame.number == 4794);
}

TEST_CASE("convert_only still reads every frame and the chosen bones exactly, max_frames bounds the count") {
    const Skeleton skeleton = mocapseg::read_asf(test_support::sample_data("sample.asf"));
    const int femur = skeleton.find("rfemur");
    REQUIRE(femur > 0);
    const AmcMotion all = mocapseg::read_amc(test_support::sample_data("sample.amc"), skeleton);

    AmcReader reader(test_support::sample_data("sample.amc"), skeleton);
    AmcFrame frame;
    REQUIRE(reader.next(frame));
    CHECK(reader.max_frames() >= 3600);
    reader.convert_only({femur});
    long frames = 1;
    while (reader.next(frame)) {
        for (int v = 0; v < 3; ++v) REQUIRE(frame.bone(femur)[v] == all.values(frames, frame.offsets[femur] + v));
        ++frames;
    }
    CHECK(frames == 3600);
}

TEST_CASE("numbers too small for a double read as zero, too large ones stay errors") {
    const AmcMotion m = read_text_as_amc("underflow.amc", "1\nroot 1e-400 -1e-400 0.000001e-320 4.9e-324 1e-330 2.5e-310\n");
    REQUIRE(m.values.cols() == 12);
    CHECK(m.values(0, 0) == 0.0);
    CHECK_FALSE(std::signbit(m.values(0, 0)));
    CHECK(m.values(0, 1) == 0.0);
    CHECK(std::signbit(m.values(0, 1)));
    CHECK(m.values(0, 2) == 0.0);
    CHECK(m.values(0, 3) == 4.9e-324);   // the smallest subnormal is in range
    CHECK(m.values(0, 4) == 0.0);
    CHECK(m.values(0, 5) == 2.5e-310);
    for (const std::string token : {"1e400", "-1e400", "123456789e302", "0.1e310"})
        CHECK_THROWS_WITH(read_text_as_amc("overflow.amc", "1\nroot " + token + " 0 0 0 0 0\n"),
                          Catch::Contains("overflow.amc:2:") && Catch::Contains("'" + token + "'"));
}

TEST_CASE("a leading UTF-8 byte order mark is skipped") {
    const std::string text = base_with(0, "");
    require_same(read_text_as_amc("bom.amc", "\xEF\xBB\xBF" + text), read_text_as_amc("plain.amc", text));
    // Only at the start of the file: elsewhere it is an error naming its line.
    CHECK_THROWS_WITH(read_text_as_amc("late_bom.amc", base_with(5, "\xEF\xBB\xBF" "femur 1 2 3")),
                      Catch::Contains("late_bom.amc:5:"));
}
