// SPDX-License-Identifier: MIT
// The command-line options of the input and of every pipeline stage: --fps, --joint-map and
// --joints do what they say, and every option error (a value a stage cannot work with, an unknown
// flag, a malformed number, options that exclude each other) exits 2 with one line of usage error,
// for the segment command and for eval alike.
#include "cli_run.hpp"
#include "test_support.hpp"

#include <mocapseg/pipeline/options.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

namespace {

namespace fs = std::filesystem;
using cli_run::cli;
using cli_run::quoted;
using cli_run::Run;
using nlohmann::json;

std::string sample() { return quoted(test_support::sample_data("sample.amc")); }
std::string truth() { return quoted(test_support::sample_data("sample_truth.tsv")); }

long lines(const std::string& text) { return static_cast<long>(std::count(text.begin(), text.end(), '\n')); }

// A BVH of 1200 frames at 120 fps whose joints carry no name a built-in map knows: joint Alpha
// swings for the first 600 frames while Beta barely moves, then the other way round.
fs::path two_joint_bvh(const fs::path& dir) {
    const fs::path path = dir / "rig.bvh";
    std::ofstream out(path);
    out << "HIERARCHY\nROOT Base\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xposition Yposition Zposition\n"
           "  JOINT Alpha\n  {\n    OFFSET 0 1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
           "    End Site\n    {\n      OFFSET 0 1 0\n    }\n  }\n"
           "  JOINT Beta\n  {\n    OFFSET 0 -1 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
           "    End Site\n    {\n      OFFSET 0 -1 0\n    }\n  }\n}\n"
           "MOTION\nFrames: 1200\nFrame Time: 0.00833333\n";
    for (int f = 0; f < 1200; ++f) {
        const bool alpha_moves = f < 600;
        const auto swing = [f](double amplitude, double rate) { return amplitude * std::sin(rate * f); };
        const double alpha[] = {alpha_moves ? swing(40, 0.2) : swing(1, 1.3), alpha_moves ? swing(20, 0.13) : swing(0.5, 1.7), 0};
        const double beta[] = {alpha_moves ? swing(1, 1.1) : swing(40, 0.2), alpha_moves ? swing(0.5, 1.9) : swing(20, 0.13), 0};
        out << "0 0 0 " << alpha[0] << " " << alpha[1] << " " << alpha[2] << " " << beta[0] << " " << beta[1] << " "
            << beta[2] << "\n";
    }
    return path;
}

// The paper's method with few clusters: the rig below changes which joint moves but not the mean pose,
// which the kernel method weighs at 1/4 (pose weight 3) and does not cut.
std::string small_run() { return "--method paper --m 2 --min-segment 5 "; }

}  // namespace

TEST_CASE("option --fps sets the rate: the paper's method keeps its cut frames, times at the given rate") {
    const Run plain = cli("--method paper " + sample());
    const Run slow = cli("--method paper --fps 60 " + sample());
    REQUIRE(plain.status == 0);
    REQUIRE(slow.status == 0);
    const json a = json::parse(plain.out);
    const json b = json::parse(slow.out);
    CHECK(a.at("fps") == 120.0);
    CHECK(b.at("fps") == 60.0);
    CHECK(b.at("frames") == a.at("frames"));
    REQUIRE(b.at("cuts").size() == a.at("cuts").size());
    REQUIRE_FALSE(b.at("cuts").empty());
    for (std::size_t c = 0; c < b.at("cuts").size(); ++c) {
        const long frame = b["cuts"][c].at("frame").get<long>();
        CHECK(frame == a["cuts"][c].at("frame").get<long>());
        CHECK(b["cuts"][c].at("time_s").get<double>() == static_cast<double>(frame - 1) / 60.0);
    }
    CHECK(b.at("segments").back().at("end_s").get<double>() == 3600.0 / 60.0);
}

TEST_CASE("option --fps sets the rate: the kernel method's clips stay 0.125 s, so they hold fewer frames") {
    const json a = json::parse(cli(sample()).out);
    const json b = json::parse(cli("--fps 60 " + sample()).out);
    CHECK(a.at("clips") == 240);   // 15 frames at 120 fps
    CHECK(b.at("clips") == 450);   // round(0.125 x 60) = 8 frames
    REQUIRE_FALSE(b.at("cuts").empty());
    for (const json& cut : b.at("cuts")) {
        CHECK((cut.at("frame").get<long>() - 1) % 8 == 0);
        CHECK(cut.at("time_s").get<double>() == static_cast<double>(cut.at("frame").get<long>() - 1) / 60.0);
    }
}

TEST_CASE("option --joint-map names the BVH joints of a rig no built-in map knows, --joints picks the feature joints") {
    const fs::path dir = cli_run::scratch("cli-options-rig");
    const std::string bvh = quoted(two_joint_bvh(dir).string());
    const fs::path map = dir / "rig.map";
    std::ofstream(map) << "# our rig\nrhumerus Alpha\nlhumerus Beta\n";

    const Run no_map = cli(small_run() + "--joints rhumerus,lhumerus " + bvh);
    CHECK(no_map.status == 1);
    CHECK(lines(no_map.err) == 1);
    CHECK(no_map.err.find("--joint-map") != std::string::npos);

    const Run mapped = cli(small_run() + "--joints rhumerus,lhumerus --joint-map " + quoted(map.string()) + " " + bvh);
    INFO(mapped.err);
    REQUIRE(mapped.status == 0);
    const json j = json::parse(mapped.out);
    CHECK(j.at("frames") == 1200);
    REQUIRE(j.at("cuts").size() == 1);
    CHECK(std::abs(j["cuts"][0].at("frame").get<long>() - 601) <= 30);   // where Alpha stops and Beta starts

    // A feature joint the map does not cover is named in the error.
    const Run unmapped = cli(small_run() + "--joints rhumerus,head --joint-map " + quoted(map.string()) + " " + bvh);
    CHECK(unmapped.status == 1);
    CHECK(unmapped.err.find("head") != std::string::npos);
}

TEST_CASE("option --joints on AMC input: fewer joints still segment the whole recording, an unknown bone is an error") {
    const Run arms = cli("--joints rhumerus,rradius,lhumerus,lradius " + sample());
    REQUIRE(arms.status == 0);
    const json j = json::parse(arms.out);
    CHECK(j.at("segments").front().at("start_frame") == 1);
    CHECK(j.at("segments").back().at("end_frame") == 3600);
    const Run unknown = cli("--joints rhumerus,tail " + sample());
    CHECK(unknown.status == 1);
    CHECK(lines(unknown.err) == 1);
    CHECK(unknown.err.find("tail") != std::string::npos);
}

TEST_CASE("eval takes a motion file by its extension in any case, as segment does") {
    const fs::path dir = cli_run::scratch("cli-options-case");
    fs::copy_file(test_support::sample_data("sample.amc"), dir / "sample.Amc");
    fs::copy_file(test_support::sample_data("sample.asf"), dir / "sample.asf");
    const std::string upper = quoted((dir / "sample.Amc").string());
    CHECK(cli(upper).status == 0);
    const Run r = cli("eval --truth " + truth() + " " + upper);
    INFO(r.err);
    CHECK(r.status == 0);
    CHECK(r.out.find("sample") != std::string::npos);
}

TEST_CASE("every value a stage cannot work with exits 2, for segment and for eval") {
    int checked = 0;
    mocapseg::Options defaults;
    mocapseg::Options::fields(defaults, [&](const auto& value, const mocapseg::OptionField& field) {
        if (!field.checked) return;
        const bool integral = std::is_integral_v<std::decay_t<decltype(value)>>;
        const auto text = [integral](double v) {
            return integral ? std::to_string(static_cast<long long>(v)) : std::to_string(v);
        };
        std::vector<std::string> bad = {text(field.min_exclusive ? field.min : field.min - 1), text(2 * field.max + 1)};
        if (field.odd) bad.push_back(text(field.min + 1));   // even, inside the bounds
        for (const std::string& v : bad)
            for (const std::string& command : {std::string(""), "eval --truth " + truth() + " "}) {
                const Run r = cli(command + "--" + field.flag + " " + v + " " + sample());
                INFO(command << "--" << field.flag << " " << v << " -> " << r.err);
                CHECK(r.status == 2);
                CHECK(lines(r.err) == 1);
                CHECK(r.err.find(field.name) != std::string::npos);
                CHECK(r.err.find("run with --help") != std::string::npos);
                CHECK(r.out.empty());
                ++checked;
            }
    });
    CHECK(checked >= 40);   // 10 checked fields, 2 or 3 bad values each, two commands
    CHECK(cli("--median-window 4 " + sample()).status == 2);   // the README's example
}

TEST_CASE("every other option error exits 2 too") {
    const std::string bvh_map = quoted(test_support::test_data("user.map"));
    for (const std::string& args :
         {"--fps 0 " + sample(), "--fps -5 " + sample(), "--fps abc " + sample(), "--k 2.5 " + sample(),
          "--seed -1x " + sample(), "--jobs 0 " + sample(), "--format xml " + sample(),
          "--report-cells 0 --report x.svg " + sample(), "--media m.mp4 " + sample(),
          "--force " + sample(), "--no-such-flag " + sample(), "--joints " + sample(),
          "eval --truth " + truth() + " --tolerance -1 " + sample(), "eval --truth " + truth() + " --format xml " + sample(),
          "eval --truth " + truth() + " --fps 0 " + sample(), "eval " + sample(), "eval --truth " + truth(),
          // Values a conversion or a range check would let through: NaN, an unsigned -1, 2^64.
          "--fps nan " + sample(), "--fps NaN " + sample(), "eval --truth " + truth() + " --tolerance nan " + sample(),
          "--seed -1 " + sample(), "--seed 18446744073709551616 " + sample(), "--k 99999999999 " + sample(),
          // A joint twice would weigh it twice.
          "--joints lfemur,rfemur,lfemur " + sample()}) {
        const Run r = cli(args);
        INFO(args << " -> " << r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.out.empty());
    }
}

namespace {

// Every field that only one method uses, with that method and its default as text.
struct MethodFlag {
    std::string flag;
    std::string value;
    mocapseg::Method method;
};

std::vector<MethodFlag> method_flags() {
    std::vector<MethodFlag> flags;
    const mocapseg::Options defaults;
    mocapseg::Options::fields(defaults, [&flags](const auto& value, const mocapseg::OptionField& field) {
        if (const std::optional<mocapseg::Method> method = mocapseg::method_of(field))
            flags.push_back({std::string("--") + field.flag, mocapseg::detail::option_value_text(value), *method});
    });
    return flags;
}

std::string other_method(mocapseg::Method method) {
    return method == mocapseg::Method::paper ? "kernel" : "paper";
}

}  // namespace

TEST_CASE("a flag only one method uses selects that method, even at its default value") {
    int checked = 0;
    for (const MethodFlag& f : method_flags()) {
        const Run r = cli(f.flag + " " + f.value + " " + sample());
        INFO(f.flag << " " << f.value << " -> " << r.err);
        REQUIRE(r.status == 0);
        CHECK(json::parse(r.out).at("parameters").at("method") == mocapseg::method_name(f.method));
        ++checked;
    }
    CHECK(checked >= 22);   // 10 flags of the paper method, 12 (so far) of the kernel method
}

TEST_CASE("a flag of the method not chosen is a usage error naming the flag and its method, for segment and eval") {
    for (const MethodFlag& f : method_flags())
        for (const std::string& command : {std::string(""), "eval --truth " + truth() + " "}) {
            const Run r = cli(command + "--method " + other_method(f.method) + " " + f.flag + " " + f.value + " " + sample());
            INFO(command << f.flag << " -> " << r.err);
            CHECK(r.status == 2);
            CHECK(lines(r.err) == 1);
            CHECK(r.err.find(f.flag + " belongs to the " + mocapseg::method_name(f.method) + " method, not to the " +
                             other_method(f.method) + " method chosen by --method") != std::string::npos);
            CHECK(r.out.empty());
        }
}

TEST_CASE("flags of both methods together are a usage error naming one of each") {
    const Run r = cli("--k 15 --penalty-s 2 " + sample());
    CHECK(r.status == 2);
    CHECK(r.err.find("--k belongs to the paper method and --penalty-s to the kernel method") != std::string::npos);
    CHECK(r.out.empty());
}

TEST_CASE("the design card's command runs the paper's method as published, and reports its parameters") {
    const Run r = cli("--k 15 --m 10 " + sample());
    INFO(r.err);
    REQUIRE(r.status == 0);
    const json parameters = json::parse(r.out).at("parameters");
    CHECK(parameters.at("method") == "paper");
    CHECK(parameters.at("k") == 15);
    CHECK(parameters.at("m") == 10);
    CHECK(parameters.contains("median_window"));
    CHECK_FALSE(parameters.contains("penalty_s"));
    // Same as --method paper: the flags select it, they do not change it.
    CHECK(r.out == cli("--method paper " + sample()).out);
    // More eigenvectors than the sample has clips is refused, not ignored.
    const Run huge = cli("--k 15 --m 100000 " + sample());
    CHECK(huge.status == 1);
    CHECK(huge.err.find("clusters m = 100000 need at least m x min_segment = 2000000 clips") != std::string::npos);
    CHECK(huge.err.find("found 240") != std::string::npos);
    CHECK(huge.out.empty());
}

TEST_CASE("--help lists each method's own flags under that method, and says the paper's select it") {
    const Run r = cli("--help");
    REQUIRE(r.status == 0);
    std::string paper_flags;
    for (const MethodFlag& f : method_flags())
        if (f.method == mocapseg::Method::paper) paper_flags += (paper_flags.empty() ? "" : ", ") + f.flag;
    CHECK(r.out.find("also chosen by any option of its own (" + paper_flags + ")") != std::string::npos);
    for (const MethodFlag& f : method_flags()) {
        const std::string header = f.method == mocapseg::Method::paper
                                       ? "Options of the paper method (any of them selects --method paper):"
                                       : "Options of the kernel method (the default):";
        const std::size_t section = r.out.find(header);
        REQUIRE(section != std::string::npos);
        const std::size_t end = r.out.find("\n\n", section);
        const std::size_t at = r.out.find("  " + f.flag + " ", section);
        INFO(f.flag);
        CHECK(at < end);
    }
}

TEST_CASE("the largest seed is taken as given") {
    const Run r = cli("--method paper --seed 18446744073709551615 " + sample());
    INFO(r.err);
    REQUIRE(r.status == 0);
    CHECK(json::parse(r.out).at("parameters").at("seed") == 18446744073709551615ULL);
}

TEST_CASE("an option that does not apply to the input is a usage error naming what it does not apply to") {
    const fs::path dir = cli_run::scratch("cli-options-not-applied");
    const std::string bvh = quoted(test_support::test_data("tiny.bvh"));
    std::ofstream(dir / "empty.asf") << "";
    std::ofstream(dir / "bad.map") << "only_one_field\n";
    struct Case {
        std::string args;
        std::string message;
    };
    for (const Case& c : std::vector<Case>{
             {"--asf " + quoted((dir / "empty.asf").string()) + " " + bvh, "--asf"},
             {"--joint-map " + quoted((dir / "bad.map").string()) + " " + sample(), "--joint-map"},
             {"--timing --format csv " + sample(), "--timing"},
             {"--timing --format labels " + sample(), "--timing"},
             {"eval --truth " + truth() + " --joint-map " + quoted((dir / "bad.map").string()) + " " + sample(), "--joint-map"},
         }) {
        const Run r = cli(c.args);
        INFO(c.args << " -> " << r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(c.message) != std::string::npos);
        CHECK(r.out.empty());
    }
    // Refused before standard input is read: there is none here, and no wait for it.
    const Run piped = cli("--input-format bvh --asf " + quoted((dir / "empty.asf").string()) + " - </dev/null");
    CHECK(piped.status == 2);
    CHECK(piped.err.find("<stdin>: --asf") != std::string::npos);
}

TEST_CASE("option --joints on AMC input refuses a bone without rotations, as on BVH input") {
    const Run r = cli("--joints lhipjoint,rhipjoint " + sample());
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("'lhipjoint' has no rotational dofs") != std::string::npos);
    CHECK(r.out.empty());
}

TEST_CASE("an output named - is standard output") {
    const fs::path dir = cli_run::scratch("cli-options-dash");
    const Run plain = cli(sample());
    REQUIRE(plain.status == 0);
    const Run dash = cli("-o - " + sample());
    CHECK(dash.status == 0);
    CHECK(dash.out == plain.out);
    const Run report = cli("--report - -o " + quoted((dir / "cuts.json").string()) + " " + sample());
    INFO(report.err);
    CHECK(report.status == 0);
    CHECK(report.out.rfind("<?xml", 0) == 0);
    CHECK(report.out.find("</svg>") != std::string::npos);
    CHECK(test_support::read_text(dir / "cuts.json") == plain.out);
    const Run both = cli("--report - " + sample());   // both would go to stdout
    CHECK(both.status == 2);
    CHECK(both.out.empty());
    const Run eval = cli("eval -o - --truth " + truth() + " " + sample());
    CHECK(eval.status == 0);
    CHECK(eval.out.find("sample") != std::string::npos);
    CHECK_FALSE(fs::exists("-"));
}

TEST_CASE("an output that is a symbolic link is written through it, the link kept") {
    const fs::path dir = cli_run::scratch("cli-options-link");
    fs::create_directories(dir / "results");
    std::ofstream(dir / "results" / "cuts.json") << "stale\n";
    fs::create_symlink(fs::path("results") / "cuts.json", dir / "link.json");
    fs::create_symlink(dir / "results" / "new.json", dir / "dangling.json");
    const Run plain = cli(sample());
    REQUIRE(plain.status == 0);
    for (const char* link : {"link.json", "dangling.json"}) {
        const Run r = cli("-o " + quoted((dir / link).string()) + " " + sample());
        INFO(link << ": " << r.err);
        CHECK(r.status == 0);
        CHECK(fs::is_symlink(dir / link));
        CHECK(test_support::read_text(dir / link) == plain.out);
    }
    CHECK(test_support::read_text(dir / "results" / "cuts.json") == plain.out);
    CHECK(test_support::read_text(dir / "results" / "new.json") == plain.out);
    // No temporary file is left beside either.
    std::size_t files = 0;
    for (const auto& entry : fs::directory_iterator(dir / "results")) files += entry.is_regular_file() ? 1 : 0;
    CHECK(files == 2);
}

TEST_CASE("eval refuses two predictions for one trial instead of keeping one") {
    const fs::path dir = cli_run::scratch("cli-options-eval-twice");
    fs::create_directories(dir / "other");
    fs::copy_file(test_support::sample_data("sample.amc"), dir / "other" / "sample.amc");
    fs::copy_file(test_support::sample_data("sample.asf"), dir / "other" / "sample.asf");
    std::ofstream(dir / "sample.txt") << "601\n";
    const Run batch = cli(sample() + " " + quoted((dir / "other" / "sample.amc").string()));
    REQUIRE(batch.status == 0);
    std::ofstream(dir / "batch.json") << batch.out;
    for (const std::string& inputs :
         {quoted((dir / "sample.txt").string()) + " " + sample(),                       // a cut list and a motion file
          sample() + " " + quoted((dir / "other" / "sample.amc").string()),             // two folders' sample.amc
          quoted((dir / "batch.json").string()),                                         // a batch of both
          quoted((dir / "sample.txt").string()) + " " + quoted((dir / "sample.txt").string())}) {
        const Run r = cli("eval --truth " + truth() + " " + inputs);
        INFO(inputs << " -> " << r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find("two predictions for trial 'sample'") != std::string::npos);
        CHECK(r.out.empty());
    }
}

TEST_CASE("eval scores a batch's results and reports the entry of a file that failed") {
    const fs::path dir = cli_run::scratch("cli-options-eval-failed");
    const Run one = cli(sample());
    REQUIRE(one.status == 0);
    std::ofstream(dir / "batch.json") << "[\n" << one.out << ",\n{\"input\": \"/data/86_01.amc\", \"error\": \"/data/86_01.amc:7: bad\"}\n]\n";
    const Run r = cli("eval --format json --truth " + truth() + " " + quoted((dir / "batch.json").string()));
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("/data/86_01.amc failed: /data/86_01.amc:7: bad") != std::string::npos);
    const json scored = json::parse(r.out);
    REQUIRE(scored.at("trials").size() == 1);
    CHECK(scored["trials"][0].at("trial") == "sample");
    CHECK(scored["trials"][0].at("A").get<double>() > 0.9);
}

TEST_CASE("eval refuses cut truth that lies past the end of the recording") {
    const fs::path dir = cli_run::scratch("cli-options-eval-past-end");
    std::ofstream(dir / "cuts.tsv") << "trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n"
                                       "sample\t1\t500\t550\t600\twalk\nsample\t2\t5000\t5050\t5100\tjump\n";
    const Run r = cli("eval --truth " + quoted((dir / "cuts.tsv").string()) + " " + sample());
    CHECK(r.status == 1);
    CHECK(r.err.find("truth cut 2 (frames 5000 to 5100) lies past the recording's 3600 frames") != std::string::npos);
    std::ofstream(dir / "sample.txt") << "601\n";   // a cut list of trial "sample", which gives no frame count
    const Run short_frames = cli("eval --frames 100 --truth " + quoted((dir / "cuts.tsv").string()) + " " +
                                 quoted((dir / "sample.txt").string()));
    CHECK(short_frames.status == 1);
    CHECK(short_frames.err.find("lies past the recording's 100 frames") != std::string::npos);
}

TEST_CASE("a directory where a file is expected is named as one") {
    const fs::path dir = cli_run::scratch("cli-options-directory");
    struct Case {
        std::string args;
        std::string message;
    };
    for (const Case& c : std::vector<Case>{
             {"eval --truth " + quoted(dir.string()) + " " + sample(), dir.string() + ": cannot read ground-truth file: it is a directory"},
             {"--asf " + quoted(dir.string()) + " " + sample(), dir.string() + ": cannot read ASF file: it is a directory"},
             {"eval --truth " + truth() + " " + quoted(dir.string()), dir.string() + ": is a directory"},
             {"--behaviour-names " + quoted(dir.string()) + " " + sample(), dir.string() + ": cannot read behaviour names file: it is a directory"},
         }) {
        const Run r = cli(c.args);
        INFO(c.args << " -> " << r.err);
        CHECK(r.status == 1);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(c.message) != std::string::npos);
    }
}

TEST_CASE("an option error quotes the value as given") {
    const Run r = cli("--penalty-s 1000001 " + sample());
    CHECK(r.status == 2);
    CHECK(r.err.find("got 1000001") != std::string::npos);
}
