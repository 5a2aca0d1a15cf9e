// SPDX-License-Identifier: MIT
// mocapseg-cli as a user meets it: exit codes (0 ok, 1 input error, 2 usage error), one-line errors
// naming the file, output formats, atomic -o, batches with a bad file, and the eval subcommand.
#include "cli_run.hpp"
#include "test_support.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using cli_run::cli;
using cli_run::Run;
using test_support::read_text;

std::string sample() { return cli_run::quoted(test_support::sample_data("sample.amc")); }

long lines(const std::string& text) { return static_cast<long>(std::count(text.begin(), text.end(), '\n')); }

fs::path scratch(const std::string& name) { return cli_run::scratch("cli") / name; }

}  // namespace

TEST_CASE("the documented command prints a JSON result") {
    const Run r = cli("--method paper --k 15 --m 10 " + sample());
    REQUIRE(r.status == 0);
    CHECK(r.err.empty());
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j.at("frames") == 3600);
    CHECK(j.at("fps") == 120.0);
    CHECK(j.at("clips") == 240);
    CHECK(j.at("parameters").at("method") == "paper");
    CHECK(j.at("parameters").at("k") == 15);
    CHECK(j.at("parameters").at("m") == 10);
    for (const auto& cut : j.at("cuts")) CHECK_FALSE(cut.contains("score"));   // the paper's method gives none
    REQUIRE(j.at("segments").size() == j.at("cuts").size() + 1);
    CHECK(j.at("segments").front().at("start_frame") == 1);
    CHECK(j.at("segments").back().at("end_frame") == 3600);
    CHECK_FALSE(j.contains("timing_ms"));
    CHECK(nlohmann::json::parse(cli("--timing " + sample()).out).contains("timing_ms"));
}

TEST_CASE("the timing output lists the stages of the method that ran, and only those") {
    const auto keys = [](const std::string& args) {
        std::vector<std::string> names;
        const auto result = nlohmann::ordered_json::parse(cli("--timing " + args).out);
        for (const auto& [key, ms] : result.at("timing_ms").items()) {
            CHECK(ms.get<double>() >= 0.0);
            names.push_back(key);
        }
        return names;
    };
    CHECK(keys(sample()) == std::vector<std::string>{"read", "features", "clip_pca", "clip_kernel", "change_points",
                                                     "cut_placement", "cut_scores", "behaviours", "total"});
    CHECK(keys("--method paper " + sample()) == std::vector<std::string>{"read", "features", "clip_pca", "graph",
                                                                         "embedding", "kmeans", "filters", "behaviours",
                                                                         "total"});
}

TEST_CASE("the default method is the kernel method: parameters in seconds, a score per cut") {
    const Run r = cli(sample());
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    CHECK(j.at("parameters").at("method") == "kernel");
    CHECK(j.at("parameters").at("clip_duration_s") == 0.125);
    CHECK(j.at("parameters").at("penalty_s") == 1.25);
    CHECK_FALSE(j.at("parameters").contains("m"));
    CHECK(j.at("clips") == 240);   // 0.125 s at 120 fps: 15 frames
    REQUIRE_FALSE(j.at("cuts").empty());
    for (const auto& cut : j.at("cuts")) {
        CHECK(cut.at("score").get<double>() >= 0.3);
        CHECK(cut.at("score").get<double>() <= 2.0);
    }
    // At 30 fps a clip is 4 frames: the same 0.125 s (rounded to whole frames).
    CHECK(nlohmann::json::parse(cli("--fps 30 " + sample()).out).at("clips") == 900);
    const Run bad = cli("--method spectral " + sample());
    CHECK(bad.status == 2);
    CHECK(bad.err.find("--method") != std::string::npos);
}

TEST_CASE("csv and text formats") {
    const Run csv = cli("--format csv " + sample());
    REQUIRE(csv.status == 0);
    CHECK(csv.out.rfind("start_frame,end_frame,start_s,end_s,cluster,behaviour\n", 0) == 0);
    const Run text = cli("--format text " + sample());
    REQUIRE(text.status == 0);
    CHECK(text.out.find("3600 frames at 120 fps") != std::string::npos);
    CHECK(lines(csv.out) == lines(text.out));  // header + one line per segment either way
}

TEST_CASE("usage errors exit 2 with one line") {
    for (const std::string& args : {std::string("--no-such-option ") + sample(), std::string("--k 1 ") + sample(),
                                    std::string("--format xml ") + sample(), std::string("")}) {
        const Run r = cli(args);
        INFO(args << " -> " << r.err);
        CHECK(r.status == 2);
        CHECK(lines(r.err) == 1);
        CHECK(r.out.empty());
    }
}

TEST_CASE("input errors exit 1 with one line naming the file") {
    const Run missing = cli("/nonexistent/take_01.amc --asf " + std::string("'") + test_support::sample_data("sample.asf") + "'");
    CHECK(missing.status == 1);
    CHECK(lines(missing.err) == 1);
    CHECK(missing.err.find("/nonexistent/take_01.amc") != std::string::npos);
    CHECK(missing.out.empty());

    const Run too_many = cli("--method paper --m 500 " + sample());
    CHECK(too_many.status == 1);
    CHECK(too_many.err.find("sample.amc") != std::string::npos);
    CHECK(too_many.err.find("clusters m = 500") != std::string::npos);

    const Run no_skeleton = cli("/nonexistent/x.amc");
    CHECK(no_skeleton.status == 1);
    CHECK(no_skeleton.err.find("--asf") != std::string::npos);
}

TEST_CASE("a bad file in a batch does not stop the others") {
    const Run r = cli(sample() + " /nonexistent/bad.bvh " + sample());
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("bad.bvh") != std::string::npos);
    const auto j = nlohmann::json::parse(r.out);
    REQUIRE(j.is_array());
    REQUIRE(j.size() == 3);  // the bad file keeps its place, with the error printed on stderr
    CHECK(j[0] == j[2]);     // the same file gives the same result, whichever thread ran it
    CHECK(j[1] == nlohmann::json{{"input", "/nonexistent/bad.bvh"}, {"error", r.err.substr(14, r.err.size() - 15)}});
    CHECK(r.err.rfind("mocapseg-cli: /nonexistent/bad.bvh: ", 0) == 0);

    const Run csv = cli("--format csv " + sample() + " /nonexistent/bad.bvh");
    CHECK(csv.status == 1);
    std::istringstream rows(csv.out);
    std::string header, row, last;
    std::getline(rows, header);
    CHECK(header == "input,start_frame,end_frame,start_s,end_s,cluster,behaviour,error");
    std::getline(rows, row);
    CHECK(row.substr(row.size() - 6) == ",-1,0,");   // the first segment's cluster (kernel: none) and behaviour, no error
    while (std::getline(rows, row)) last = row;
    CHECK(last.rfind("/nonexistent/bad.bvh,,,,,,,\"/nonexistent/bad.bvh: ", 0) == 0);
    CHECK(last.back() == '"');
}

TEST_CASE("an output file gets the whole result, or nothing") {
    const fs::path target = scratch("result.json");
    fs::remove(target);
    REQUIRE(cli("-o '" + target.string() + "' " + sample()).status == 0);
    CHECK(nlohmann::json::parse(read_text(target)).at("frames") == 3600);
    for (const auto& entry : fs::directory_iterator(target.parent_path()))
        CHECK(entry.path().filename().string().find(".result.json.") == std::string::npos);  // no temp file left

    const fs::path unwritable = scratch("missing-folder") / "result.json";
    const Run r = cli("-o '" + unwritable.string() + "' " + sample());
    CHECK(r.status == 1);
    CHECK(r.err.find(unwritable.string()) != std::string::npos);
    CHECK_FALSE(fs::exists(unwritable));

    const fs::path failed = scratch("failed.json");
    fs::remove(failed);
    CHECK(cli("-o '" + failed.string() + "' --method paper --m 500 " + sample()).status == 1);
    CHECK_FALSE(fs::exists(failed));
}

TEST_CASE("eval scores the sample against its truth") {
    const Run r = cli("eval --format json --truth '" + test_support::sample_data("sample_truth.tsv") + "' " + sample());
    REQUIRE(r.status == 0);
    const auto j = nlohmann::json::parse(r.out);
    REQUIRE(j.at("trials").size() == 1);
    CHECK(j.at("trials")[0].at("trial") == "sample");
    CHECK(j.at("trials")[0].at("truth_cuts") == 5);
    CHECK(j.at("tolerance_s") == 0.5);

    const Run bad_truth = cli("eval --truth /nonexistent/truth.tsv " + sample());
    CHECK(bad_truth.status == 1);
    CHECK(bad_truth.err.find("/nonexistent/truth.tsv") != std::string::npos);
}

TEST_CASE("the usage line names mocapseg-cli, not the path it was started by") {
    const Run help = cli("--help");
    CHECK(help.status == 0);
    CHECK(help.out.find("Usage: mocapseg-cli [OPTIONS]") != std::string::npos);
    CHECK(help.out.find(MOCAPSEG_CLI) == std::string::npos);
}

TEST_CASE("the CLI names options by their flags where the library names them by their field") {
    const Run bad = cli("--median-window 4 " + sample());
    CHECK(bad.status == 2);
    CHECK(bad.err.find("invalid --median-window (median window): must be odd") != std::string::npos);
    CHECK(bad.err.find("option '") == std::string::npos);
    const Run too_many = cli("--method paper --m 500 " + sample());
    CHECK(too_many.err.find("use a smaller --m or --min-segment, or a shorter --k") != std::string::npos);
    const Run kernel = cli("--penalty-s -1 " + sample());   // key penalty_s, flag --penalty-s
    CHECK(kernel.status == 2);
    CHECK(kernel.err.find("invalid --penalty-s ") != std::string::npos);
    const Run no_skeleton = cli("/nonexistent/x.amc");
    CHECK(no_skeleton.err.find("name one with --asf") != std::string::npos);
}

TEST_CASE("the joint list is one argument, comma- or space-separated: spread over arguments it is a usage error that says so") {
    const Run comma = cli("--joints lfemur,rfemur,ltibia,rtibia " + sample());
    CHECK(comma.status == 0);
    const Run quoted = cli("--joints 'lfemur rfemur, ltibia rtibia' " + sample());
    CHECK(quoted.status == 0);
    CHECK(quoted.out == comma.out);
    CHECK(cli("--joints ,, " + sample()).status == 2);
    const Run spaced = cli("--joints lfemur rfemur " + sample());
    CHECK(spaced.status == 2);
    CHECK(spaced.err.find("'rfemur' is no motion file") != std::string::npos);
    CHECK(spaced.err.find("--joints lfemur,rfemur") != std::string::npos);
    const Run help = cli("--help");
    CHECK(help.out.find("--joints JOINT,JOINT,...") != std::string::npos);
}

TEST_CASE("eval scores other tools' cuts: JSON with only cuts, a bare list, or plain text") {
    // The sample's truth cuts are the last frames 600, 1200, 1800, 2400 and 3000 (most likely), so
    // these first frames of new segments score exactly: A = 1, strict F1 = 1.
    const auto dir = cli_run::scratch("eval-other-tools");
    const std::string truth = "--truth " + cli_run::quoted(test_support::sample_data("sample_truth.tsv"));
    const auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return cli_run::quoted((dir / name).string());
    };
    for (const std::string& file : {write("sample.json", R"({"cuts": [601, 1201, 1801, 2401, 3001]})"),
                                    write("sample.cuts.json", R"({"input": "sample.amc", "frames": 3600, "cuts": [{"frame": 601}, 1201, 1801, 2401, 3001]})"),
                                    write("sample_list.json", "[601, 1201, 1801, 2401, 3001]"),
                                    write("sample.txt", "# from my tool\n601 1201\n1801, 2401\n\n3001\n")}) {
        const std::string trial = file.find("sample_list") != std::string::npos ? "sample_list" : "sample";
        const Run r = cli("eval --format json --frames 3600 " + truth + " " + file);
        INFO(file << ": " << r.err);
        if (trial != "sample") {   // the trial is the file's name: sample_list has no truth
            CHECK(r.status == 1);
            CHECK(r.err.find("sample_list") != std::string::npos);
            continue;
        }
        REQUIRE(r.status == 0);
        const auto m = nlohmann::json::parse(r.out).at("trials")[0];
        CHECK(m.at("A") == 1.0);
        CHECK(m.at("strict").at("f1") == 1.0);
        CHECK(m.at("predicted_cuts") == 5);
    }
    const Run no_cuts = cli("eval " + truth + " " + write("sample.json", R"({"input": "sample.amc", "segments": []})"));
    CHECK(no_cuts.status == 1);
    CHECK(no_cuts.err.find("expected a mocapseg result or an object with \"cuts\": [frames], found no \"cuts\"") != std::string::npos);
    const Run bad_cut = cli("eval " + truth + " " + write("sample.json", R"({"cuts": [601, "x"]})"));
    CHECK(bad_cut.err.find("cut 2 is not a frame number") != std::string::npos);
    const Run bad_text = cli("eval " + truth + " " + write("sample.txt", "601\n12x\n"));
    CHECK(bad_text.err.find("sample.txt:2: expected cut frame numbers >= 1") != std::string::npos);
    CHECK(bad_text.err.find("json.exception") == std::string::npos);
}

TEST_CASE("standard input is read as -, in the format --input-format names") {
    const std::string asf = cli_run::quoted(test_support::sample_data("sample.asf"));
    const Run piped = cli("--input-format amc --asf " + asf + " - < " + sample());
    REQUIRE(piped.status == 0);
    const Run direct = cli(sample());
    const auto a = nlohmann::json::parse(piped.out), b = nlohmann::json::parse(direct.out);
    CHECK(a.at("input") == "-");
    CHECK(a.at("cuts") == b.at("cuts"));
    CHECK(cli("- < " + sample()).status == 2);                                   // format not given
    CHECK(cli("--input-format amc - < " + sample()).err.find("needs --asf") != std::string::npos);
    CHECK(cli("--input-format bvh " + sample()).status == 2);                    // only for -
    const Run bad = cli("--input-format bvh - < " + sample());                    // AMC text read as BVH
    CHECK(bad.status == 1);
    CHECK(bad.err.rfind("mocapseg-cli: <stdin>:1: ", 0) == 0);
}

namespace {

// The sample's frames from `first` on, renumbered from 1, as an AMC of its own beside sample.asf's copy.
fs::path sample_from_frame(long first, const std::string& name) {
    const std::string text = read_text(test_support::sample_data("sample.amc"));
    std::string out;
    long frame = 0;
    std::size_t at = 0;
    while (at < text.size()) {
        const std::size_t end = text.find('\n', at);
        const std::string line = text.substr(at, end - at);
        at = end == std::string::npos ? text.size() : end + 1;
        const bool number = !line.empty() && std::all_of(line.begin(), line.end(), [](char c) { return c >= '0' && c <= '9'; });
        if (number) frame = std::stol(line);
        if (frame == 0) out += line + "\n";                                    // header
        else if (number && frame >= first) out += std::to_string(frame - first + 1) + "\n";
        else if (frame >= first) out += line + "\n";
    }
    const fs::path dir = cli_run::scratch("behaviours");
    std::ofstream(dir / name, std::ios::binary) << out;
    fs::copy_file(test_support::sample_data("sample.asf"), dir / "sample.asf");
    return dir / name;
}

std::vector<int> behaviours_of(const nlohmann::json& result) {
    std::vector<int> ids;
    for (const auto& s : result.at("segments")) ids.push_back(s.at("behaviour"));
    return ids;
}

// The behaviour covering most of frames first..last of `result`.
int behaviour_over(const nlohmann::json& result, long first, long last) {
    std::map<int, long> frames;
    for (const auto& s : result.at("segments"))
        frames[s.at("behaviour").get<int>()] +=
            std::max(0L, std::min(s.at("end_frame").get<long>(), last) - std::max(s.at("start_frame").get<long>(), first) + 1);
    return std::max_element(frames.begin(), frames.end(), [](auto a, auto b) { return a.second < b.second; })->first;
}

}  // namespace

TEST_CASE("behaviours: repeated motion shares an id, and --shared-behaviours names a batch in one space") {
    // The sample is walk, jump, walk, punch, leg kick, squat; its second half (from frame 1801)
    // is punch, leg kick, squat alone.
    const fs::path half = sample_from_frame(1801, "second_half.amc");
    const Run apart = cli(sample() + " " + cli_run::quoted(half.string()));
    REQUIRE(apart.status == 0);
    const auto a = nlohmann::json::parse(apart.out);
    const std::vector<int> whole = behaviours_of(a.at(0));
    REQUIRE(whole.size() == 6);
    CHECK(whole == std::vector<int>{0, 1, 0, 2, 3, 4});
    CHECK(behaviour_over(a.at(1), 1, 600) == 0);   // alone, the half is numbered from its punch
    CHECK(a.at(0).at("behaviours").size() == 5);
    CHECK(a.at(0).at("behaviours").at(0).at("name") == "B0");
    CHECK(a.at(0).at("behaviours").at(0).at("segments") == 2);

    const Run shared = cli("--shared-behaviours -j 2 " + sample() + " " + cli_run::quoted(half.string()));
    REQUIRE(shared.status == 0);
    const auto s = nlohmann::json::parse(shared.out);
    CHECK(behaviours_of(s.at(0)) == whole);   // a batch never regroups a file, only renames
    // Punch, leg kick and squat (each 600 frames) get the sample's ids for them, whatever the cuts.
    for (const long start : {1, 601, 1201})
        CHECK(behaviour_over(s.at(1), start, start + 599) == behaviour_over(s.at(0), 1800 + start, 2399 + start));
    CHECK(behaviour_over(s.at(1), 1, 600) == 2);
}

TEST_CASE("a behaviour names file names behaviours in every format, and a bad one is refused") {
    const fs::path names = scratch("names.txt");
    std::ofstream(names) << "# the sample\nB0 walk\nB1 jump\n";
    const std::string with_names = "--behaviour-names " + cli_run::quoted(names.string()) + " ";
    const auto j = nlohmann::json::parse(cli(with_names + sample()).out);
    CHECK(j.at("behaviours").at(0).at("name") == "walk");
    CHECK(j.at("behaviours").at(1).at("name") == "jump");
    CHECK(j.at("behaviours").at(2).at("name") == "B2");
    const Run labels = cli(with_names + "--format labels " + sample());
    REQUIRE(labels.status == 0);
    CHECK(labels.out.find("\twalk\n") != std::string::npos);
    CHECK(labels.out.find("\tB2\n") != std::string::npos);
    CHECK(cli(with_names + "--format eaf " + sample()).out.find("<ANNOTATION_VALUE>jump</ANNOTATION_VALUE>") != std::string::npos);

    std::ofstream(names) << "B0 walk\nB0 run\n";
    const Run bad = cli(with_names + sample());
    CHECK(bad.status == 1);
    CHECK(bad.out.empty());
    CHECK(bad.err.find(names.string() + ":2: B0 is named twice ('walk' and 'run')") != std::string::npos);
    CHECK(lines(bad.err) == 1);
}
