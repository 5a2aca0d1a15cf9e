// SPDX-License-Identifier: MIT
#include "test_support.hpp"

#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/io/synthetic.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <csignal>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

using namespace mocapseg;
using Catch::Contains;

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
    std::vector<std::string> parts;
    std::istringstream in(text);
    for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
    return parts;
}

// A deliberately naive AMC reader of the test's own, independent of src/amc.cpp: one map from bone
// name to values per frame. Throws on anything out of place (one assertion per line would make the
// test slow), which Catch reports as a failure.
struct ParsedAmc {
    std::vector<std::string> header;
    std::vector<std::map<std::string, std::vector<double>>> frames;
};

ParsedAmc parse_amc_text(const std::string& amc) {
    ParsedAmc parsed;
    long line_number = 0;
    const auto expect = [&](bool ok, const char* what) {
        if (!ok) throw std::runtime_error("AMC line " + std::to_string(line_number) + ": expected " + what);
    };
    for (const std::string& line : split(amc, '\n')) {
        ++line_number;
        expect(!line.empty() && line.back() != '\r', "a non-empty line ending in LF alone");
        if (line[0] == '#' || line[0] == ':') {
            expect(parsed.frames.empty(), "header lines before the first frame only");
            parsed.header.push_back(line);
        } else if (line.find_first_not_of("0123456789") == std::string::npos) {
            expect(std::stol(line) == static_cast<long>(parsed.frames.size()) + 1, "frame numbers 1, 2, 3, ...");
            parsed.frames.emplace_back();
        } else {
            expect(!parsed.frames.empty(), "a frame number before the first bone line");
            std::vector<std::string> words = split(line, ' ');
            std::vector<double> values;
            for (std::size_t i = 1; i < words.size(); ++i) {
                char* end = nullptr;
                values.push_back(std::strtod(words[i].c_str(), &end));
                expect(*end == '\0', "numbers after the bone name");
            }
            expect(parsed.frames.back().emplace(words[0], values).second, "each bone once per frame");
        }
    }
    return parsed;
}

// The default recording, parsed once: several test cases and sections look at it.
const ParsedAmc& default_amc() {
    static const ParsedAmc parsed = parse_amc_text(make_synthetic(SyntheticOptions{}).amc);
    return parsed;
}

// Values of one dof over 0-based frames [first, last).
std::vector<double> series(const ParsedAmc& amc, const std::string& bone, int dof, long first, long last) {
    std::vector<double> values;
    for (long f = first; f < last; ++f) values.push_back(amc.frames[static_cast<std::size_t>(f)].at(bone)[static_cast<std::size_t>(dof)]);
    return values;
}

double mean(const std::vector<double>& x) {
    double sum = 0;
    for (double v : x) sum += v;
    return sum / static_cast<double>(x.size());
}

double stddev(const std::vector<double>& x) {
    const double m = mean(x);
    double sum = 0;
    for (double v : x) sum += (v - m) * (v - m);
    return std::sqrt(sum / static_cast<double>(x.size()));
}

double correlation(const std::vector<double>& x, const std::vector<double>& y) {
    const double mx = mean(x), my = mean(y);
    double sxy = 0, sxx = 0, syy = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
        sxy += (x[i] - mx) * (y[i] - my);
        sxx += (x[i] - mx) * (x[i] - mx);
        syy += (y[i] - my) * (y[i] - my);
    }
    return sxy / std::sqrt(sxx * syy);
}

SyntheticOptions with_frames(long frames) {
    SyntheticOptions options;
    options.frames = frames;
    return options;
}

}  // namespace

TEST_CASE("the default recording reproduces data/sample.* byte for byte", "[synthetic]") {
    const SyntheticRecording r = make_synthetic(SyntheticOptions{});
    CHECK(r.asf == test_support::read_text(test_support::sample_data("sample.asf")));
    CHECK(r.amc == test_support::read_text(test_support::sample_data("sample.amc")));
    CHECK(r.truth_tsv == test_support::read_text(test_support::sample_data("sample_truth.tsv")));
}

TEST_CASE("the same options give the same recording, another seed another motion", "[synthetic]") {
    SyntheticOptions options;
    options.frames = 700;
    options.seed = 7;
    const SyntheticRecording a = make_synthetic(options);
    const SyntheticRecording b = make_synthetic(options);
    CHECK(a.amc == b.amc);
    CHECK(a.asf == b.asf);
    CHECK(a.truth_tsv == b.truth_tsv);

    options.seed = 8;
    const SyntheticRecording c = make_synthetic(options);
    CHECK(c.amc != a.amc);
    CHECK(c.asf == a.asf);              // the skeleton does not depend on the seed
    CHECK(c.truth_tsv == a.truth_tsv);  // nor do the cuts
}

TEST_CASE("default cuts sit in the middle of 0.5 s fades between 5 s segments", "[synthetic]") {
    const SyntheticRecording r = make_synthetic(SyntheticOptions{});
    // 600 frames per segment, fades of 60 frames: frames 571..630 around the first cut, and so on.
    CHECK(r.cuts == std::vector<long>{600, 1200, 1800, 2400, 3000});
    REQUIRE(r.transitions.size() == 5);
    CHECK(r.transitions[0].earliest == 571);
    CHECK(r.transitions[0].latest == 630);
    CHECK(r.transitions[4].earliest == 2971);
    CHECK(r.transitions[4].latest == 3030);
    CHECK(r.truth_tsv ==
          "trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n"
          "sample\t1\t571\t600\t630\twalk\n"
          "sample\t2\t1171\t1200\t1230\tjump\n"
          "sample\t3\t1771\t1800\t1830\twalk\n"
          "sample\t4\t2371\t2400\t2430\tpunch\n"
          "sample\t5\t2971\t3000\t3030\tleg_kick\n");
}

TEST_CASE("a recording has the frames asked for and a cut per full transition", "[synthetic]") {
    // A cut exists when the segment after it keeps at least 300 frames: floor((frames - 300) / 600).
    const std::vector<std::pair<long, std::size_t>> cases{{1, 0}, {899, 0}, {900, 1}, {3600, 5}, {10616, 17}};
    for (const auto& [frames, cuts] : cases) {
        CAPTURE(frames);
        const SyntheticRecording r = make_synthetic(with_frames(frames));
        const ParsedAmc amc = parse_amc_text(r.amc);
        CHECK(amc.frames.size() == static_cast<std::size_t>(frames));
        CHECK(amc.header.back() == ":DEGREES");
        CHECK(r.cuts.size() == cuts);
        CHECK(split(r.truth_tsv, '\n').size() == cuts + 1);
        std::size_t malformed_frames = 0;
        for (const auto& frame : amc.frames)
            malformed_frames += frame.size() != 29 ||  // root and the 28 bones that have dofs
                                frame.at("root").size() != 6 || frame.at("lowerback").size() != 3 ||
                                frame.at("rradius").size() != 1 || frame.at("lclavicle").size() != 2;
        CHECK(malformed_frames == 0);
    }
}

TEST_CASE("the cuts of a long recording increase, lie inside it and cycle the sequence", "[synthetic]") {
    const SyntheticOptions options = with_frames(10616);
    const std::vector<SyntheticCut> cuts = synthetic_cuts(options);
    REQUIRE(cuts.size() == 17);
    long previous = 1;
    for (const SyntheticCut& cut : cuts) {
        CHECK(previous < cut.earliest);
        CHECK(cut.earliest < cut.most_likely);
        CHECK(cut.most_likely < cut.latest);
        CHECK(cut.latest < options.frames);
        CHECK(cut.before != cut.after);
        previous = cut.latest;
    }
    // walk jump walk punch leg_kick squat, then from the start: the 6th cut ends squat.
    CHECK(cuts[5].before == Behaviour::squat);
    CHECK(cuts[5].after == Behaviour::walk);
    CHECK(cuts[16].before == Behaviour::leg_kick);
    const std::vector<std::string> rows = split(synthetic_truth_tsv(options), '\n');
    CHECK(rows[6] == "sample\t6\t3571\t3600\t3630\tsquat");
}

TEST_CASE("every AMC value is a finite number written with at most 4 decimals", "[synthetic]") {
    const SyntheticRecording r = make_synthetic(SyntheticOptions{});
    const ParsedAmc& amc = default_amc();
    std::size_t values = 0, not_finite = 0, too_precise = 0;
    for (const auto& frame : amc.frames)
        for (const auto& bone : frame)
            for (double v : bone.second) {
                ++values;
                not_finite += !std::isfinite(v);
            }
    for (const std::string& line : split(r.amc, '\n'))
        for (const std::string& word : split(line, ' ')) {
            const std::size_t point = word.find('.');
            too_precise += line[0] != '#' && point != std::string::npos && word.size() - point - 1 > 4;
        }
    CHECK(values == 3600 * 62);
    CHECK(not_finite == 0);
    CHECK(too_precise == 0);
}

TEST_CASE("each behaviour moves its own joints", "[synthetic]") {
    const ParsedAmc& amc = default_amc();
    // Segment k's own frames, away from the fades: [600 k + 60, 600 k + 540).
    const auto segment = [&](int k, const std::string& bone, int dof) {
        return series(amc, bone, dof, 600L * k + 60, 600L * k + 540);
    };
    SECTION("walk: legs swing in opposition, each arm against its leg") {
        CHECK(correlation(segment(0, "rfemur", 0), segment(0, "lfemur", 0)) < -0.95);
        CHECK(correlation(segment(0, "rfemur", 0), segment(0, "rhumerus", 0)) < -0.95);
        CHECK(stddev(segment(0, "rfemur", 0)) > 10);
    }
    SECTION("jump: both legs flex together and the arms go up") {
        CHECK(correlation(segment(1, "rfemur", 0), segment(1, "lfemur", 0)) > 0.95);
        CHECK(correlation(segment(1, "rtibia", 0), segment(1, "ltibia", 0)) > 0.95);
        const std::vector<double> arm = segment(1, "rhumerus", 0);
        CHECK(*std::min_element(arm.begin(), arm.end()) < -120);  // above shoulder height
    }
    SECTION("punch: the arms move, the legs stand still") {
        CHECK(stddev(segment(3, "rradius", 0)) > 20);
        CHECK(stddev(segment(3, "lradius", 0)) > 20);
        CHECK(stddev(segment(3, "rfemur", 0)) < 0.5);
        CHECK(stddev(segment(3, "ltibia", 0)) < 0.5);
    }
    SECTION("leg kick: one femur swings widely, the other stands") {
        const std::vector<double> kick = segment(4, "rfemur", 0);
        CHECK(*std::min_element(kick.begin(), kick.end()) < -60);
        CHECK(stddev(segment(4, "lfemur", 0)) < 0.5);
    }
    SECTION("squat: deep knee bends on both legs") {
        const std::vector<double> knee = segment(5, "ltibia", 0);
        CHECK(*std::max_element(knee.begin(), knee.end()) > 90);
        CHECK(correlation(segment(5, "rtibia", 0), segment(5, "ltibia", 0)) > 0.95);
    }
    SECTION("no joint is ever exactly constant") {
        for (int k = 0; k < 6; ++k) {
            CAPTURE(k);
            CHECK(stddev(segment(k, "head", 2)) > 0.05);
            CHECK(stddev(segment(k, "lfingers", 0)) > 0.05);
        }
    }
}

TEST_CASE("behaviours cross-fade without jumps", "[synthetic]") {
    const ParsedAmc& amc = default_amc();
    // Switching from the jump's raised arms (about -150 degrees) to the walk's (about 0) in one
    // frame would be a step of over 100 degrees; a 60-frame fade keeps every step small.
    double largest_step = 0;
    for (std::size_t f = 1; f < amc.frames.size(); ++f)
        for (const auto& [bone, values] : amc.frames[f]) {
            if (bone == "root") continue;  // translations and the wrapped heading
            for (std::size_t d = 0; d < values.size(); ++d)
                largest_step = std::max(largest_step, std::abs(values[d] - amc.frames[f - 1].at(bone)[d]));
        }
    CHECK(largest_step < 10.0);
}

TEST_CASE("a longer recording begins exactly like a shorter one", "[synthetic]") {
    const std::string short_amc = make_synthetic(with_frames(3600)).amc;
    const std::string long_amc = make_synthetic(with_frames(10616)).amc;
    // Compare after the comment line (it states the frame count) up to frame 3500, before the
    // shorter recording's last segment stops where the longer one fades on.
    const auto body = [](const std::string& amc) {
        const std::size_t start = amc.find(":FULLY-SPECIFIED");
        return amc.substr(start, amc.find("\n3500\n") - start);
    };
    CHECK(body(short_amc) == body(long_amc));
    CHECK(body(short_amc).find("\n3499\n") != std::string::npos);
}

TEST_CASE("write_synthetic_files writes the three files and leaves no temporary behind", "[synthetic]") {
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / "mocapseg-test-synthetic" / "out";
    std::filesystem::remove_all(dir.parent_path());
    SyntheticOptions options;
    options.frames = 1000;
    options.name = "trial";
    options.sequence = {Behaviour::arm_circle, Behaviour::squat};
    // A file of the user's that a fixed temporary name would have overwritten and then removed.
    std::filesystem::create_directories(dir);
    std::ofstream(dir / "trial.amc.tmp") << "mine\n";
    write_synthetic_files(dir.string(), options);
    const SyntheticRecording r = make_synthetic(options);
    CHECK(test_support::read_text((dir / "trial.asf").string()) == r.asf);
    CHECK(test_support::read_text((dir / "trial.amc").string()) == r.amc);
    CHECK(test_support::read_text((dir / "trial_truth.tsv").string()) == r.truth_tsv);
    CHECK(test_support::read_text((dir / "trial.amc.tmp").string()) == "mine\n");
    CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 4);
    std::filesystem::remove(dir / "trial.amc.tmp");

    // A write that fails half-way (a 64 kB file-size limit; the AMC of 20,000 frames is ~6 MB)
    // leaves the previous AMC as it was and no temporary file: the child reports an Error.
    options.frames = 20000;
    const pid_t child = ::fork();
    REQUIRE(child >= 0);
    if (child == 0) {
        ::signal(SIGXFSZ, SIG_IGN);   // the write fails with EFBIG instead of killing the process
        const rlimit small{64 * 1024, 64 * 1024};
        ::setrlimit(RLIMIT_FSIZE, &small);
        try {
            write_synthetic_files(dir.string(), options);
        } catch (const Error&) {
            ::_exit(3);
        }
        ::_exit(0);
    }
    int status = 0;
    REQUIRE(::waitpid(child, &status, 0) == child);
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 3);
    CHECK(test_support::read_text((dir / "trial.amc").string()) == r.amc);
    CHECK(std::distance(std::filesystem::directory_iterator(dir), std::filesystem::directory_iterator()) == 3);

    // A directory that cannot exist, below a regular file, is reported by name.
    const std::string below_file = (dir / "trial.asf" / "sub").string();
    REQUIRE_THROWS_AS(write_synthetic_files(below_file, options), Error);
    REQUIRE_THROWS_WITH(write_synthetic_files(below_file, options), Contains(below_file));
    std::filesystem::remove_all(dir.parent_path());
}

TEST_CASE("options that cannot work are rejected by name", "[synthetic]") {
    SyntheticOptions options;
    SECTION("frames") {
        options.frames = 0;
        REQUIRE_THROWS_WITH(make_synthetic(options), Contains("frames") && Contains("found 0"));
    }
    SECTION("fps") {
        options.fps = -120;
        REQUIRE_THROWS_WITH(synthetic_cuts(options), Contains("fps"));
    }
    SECTION("segments no longer than their fades") {
        options.segment_seconds = 0.5;
        REQUIRE_THROWS_WITH(synthetic_cuts(options), Contains("segment_seconds") && Contains("transition_seconds"));
    }
    SECTION("negative noise") {
        options.noise_degrees = -1;
        REQUIRE_THROWS_WITH(validate(options), Contains("noise_degrees"));
    }
    SECTION("one behaviour only") {
        options.sequence = {Behaviour::walk};
        REQUIRE_THROWS_WITH(validate(options), Contains("sequence") && Contains("found 1"));
    }
    SECTION("neighbours repeat, also across the cycle") {
        options.sequence = {Behaviour::walk, Behaviour::jump, Behaviour::walk};
        REQUIRE_THROWS_WITH(validate(options), Contains("sequence") && Contains("walk at 2 and 0"));
    }
    SECTION("a name with a slash") {
        options.name = "a/b";
        REQUIRE_THROWS_WITH(validate(options), Contains("name") && Contains("'a/b'"));
    }
}

TEST_CASE("behaviour names round-trip and unknown names are listed", "[synthetic]") {
    for (Behaviour b : {Behaviour::walk, Behaviour::jump, Behaviour::punch, Behaviour::leg_kick, Behaviour::squat,
                        Behaviour::arm_circle})
        CHECK(parse_behaviour(behaviour_name(b)) == b);
    CHECK(behaviour_name(Behaviour::leg_kick) == "leg_kick");
    REQUIRE_THROWS_WITH(parse_behaviour("dance"), Contains("'dance'") && Contains("arm_circle"));
}

TEST_CASE("the sample files parse with the ASF and AMC readers", "[synthetic]") {
    const Skeleton skeleton = read_asf(test_support::sample_data("sample.asf"));
    REQUIRE(skeleton.bones.size() == 31);  // root and 30 bones, as in CMU subject 86
    CHECK(skeleton.bones[0].dofs.size() == 6);
    const int femur = skeleton.find("rfemur");
    REQUIRE(femur > 0);
    CHECK(skeleton.bones[static_cast<std::size_t>(femur)].dofs == std::vector<Dof>{Dof::rx, Dof::ry, Dof::rz});
    CHECK(skeleton.bones[static_cast<std::size_t>(skeleton.find("lclavicle"))].dofs == std::vector<Dof>{Dof::ry, Dof::rz});
    CHECK(skeleton.bones[static_cast<std::size_t>(skeleton.find("rhumerus"))].parent == skeleton.find("rclavicle"));
    CHECK(skeleton.bones[static_cast<std::size_t>(skeleton.find("thorax"))].children.size() == 3);

    const AmcMotion motion = read_amc(test_support::sample_data("sample.amc"), skeleton);
    REQUIRE(motion.values.rows() == 3600);
    CHECK(motion.frame_numbers.front() == 1);
    CHECK(motion.frame_numbers.back() == 3600);
    CHECK(motion.degrees);
    CHECK(motion.bones_present.size() == 29);
    // The reader puts the same numbers where this test's own parser finds them.
    const ParsedAmc text = parse_amc_text(test_support::read_text(test_support::sample_data("sample.amc")));  // not default_amc(): the file itself
    const int tibia = skeleton.find("ltibia");
    for (long f : {0L, 1234L, 3599L})
        CHECK(motion.values(f, motion.offsets[static_cast<std::size_t>(tibia)]) ==
              text.frames[static_cast<std::size_t>(f)].at("ltibia")[0]);
}
