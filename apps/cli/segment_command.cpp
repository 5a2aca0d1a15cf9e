#include "commands.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/eval/evaluation.hpp>
#include <mocapseg/outputs/formats.hpp>
#include <mocapseg/outputs/report.hpp>
#include <mocapseg/outputs/split.hpp>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

namespace cli {

void add_pipeline_options(CLI::App& app, mocapseg::Options& o, mocapseg::InputOptions& input) {
    app.add_option("--k", o.clip_length, "frames per clip")->capture_default_str()->check(CLI::Range(2, 100000));
    app.add_option("--m", o.clusters, "number of clusters (eigenvectors)")->capture_default_str()->check(CLI::Range(1, 100000));
    app.add_option("--variance", o.variance_kept, "share of a clip's variance its PCA axes keep")
        ->capture_default_str()->check(CLI::Range(1e-9, 1.0));
    app.add_option("--sigma", o.sigma, "temporal Gaussian width, in clips")->capture_default_str()->check(CLI::Range(1e-6, 1e6));
    app.add_option("--neighbours", o.neighbours, "graph edges kept per clip (K)")->capture_default_str()->check(CLI::Range(1, 100000));
    app.add_option("--median-window", o.median_window, "largest adaptive-median window (odd)")->capture_default_str()->check(CLI::Range(3, 10001));
    app.add_option("--mode-window", o.mode_window, "most-frequent filter window in clips (odd)")->capture_default_str()->check(CLI::Range(1, 10001));
    app.add_option("--min-segment", o.min_segment, "merge segments shorter than this many clips")->capture_default_str()->check(CLI::Range(1, 1000000));
    app.add_option("--seed", o.seed, "k-means++ seed")->capture_default_str();
    app.add_option("--restarts", o.restarts, "k-means++ restarts")->capture_default_str()->check(CLI::Range(1, 10000));
    app.add_option("--fps", input.fps, "frame rate override (AMC default 120, BVH from Frame Time)")->check(CLI::Range(1e-6, 1e6));
    app.add_option("--asf", input.skeleton, "ASF skeleton for AMC input (default: SS.asf beside SS_TT.amc)");
    app.add_option("--joint-map", input.joint_map, "BVH joint map file: lines 'feature_joint bvh_joint'");
    app.add_option("--joints", input.joints, "comma-separated feature joints (default: the paper's 14)")
        ->delimiter(',')->allow_extra_args(false);
}

void write_output(const std::string& path, const std::string& content) {
    if (!path.empty()) return mocapseg::write_file_atomically(path, content);
    std::cout << content << std::flush;
    if (!std::cout) throw mocapseg::Error("<stdout>", "cannot write output");
}

void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& task) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t threads = std::min<std::size_t>(count, jobs > 0 ? static_cast<std::size_t>(jobs) : cores);
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i = next++; i < count; i = next++) task(i);
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
}

namespace {

std::string with_input_column(const std::string& csv, const std::string& input, bool header) {
    std::stringstream in(csv);
    std::string out;
    std::string line;
    std::getline(in, line);
    if (header) out += "input," + line + "\n";
    while (std::getline(in, line)) out += input + "," + line + "\n";
    return out;
}

using Results = std::vector<std::optional<mocapseg::Result>>;

// The truth of `input`'s trial from the merged truth files.
mocapseg::TrialTruth truth_of(const std::string& input, const std::vector<std::string>& truth_files) {
    mocapseg::TruthSet truth;
    for (const std::string& file : truth_files) truth = mocapseg::merge_truth(std::move(truth), mocapseg::read_truth(file));
    const std::string trial = mocapseg::trial_name(input);
    const auto found = truth.find(trial);
    if (found == truth.end())
        throw mocapseg::Error(truth_files.front(), "has no truth for trial '" + trial + "' (the name of " + input + ")");
    return found->second;
}

// Checks every target of every input before writing any, so that a refusal writes nothing.
void split_all(const std::vector<std::string>& files, const Results& results, const std::string& folder, bool force) {
    std::vector<std::string> targets;
    for (std::size_t i = 0; i < files.size(); ++i)
        if (results[i]) {
            const std::vector<std::string> paths = mocapseg::split_paths(files[i], results[i]->segments, folder);
            targets.insert(targets.end(), paths.begin(), paths.end());
        }
    if (!force) mocapseg::require_absent(targets);
    std::sort(targets.begin(), targets.end());
    const auto twice = std::adjacent_find(targets.begin(), targets.end());
    if (twice != targets.end())
        throw mocapseg::Error(*twice, "would be written for two inputs; split inputs with the same trial name separately");
    for (std::size_t i = 0; i < files.size(); ++i)
        if (results[i]) mocapseg::split_motion_file(files[i], results[i]->segments, folder, {force});
}

}  // namespace

void SegmentCommand::add_to(CLI::App& app) {
    add_pipeline_options(app, options_, input_);
    app.add_option("files", files_, "motion files (.amc or .bvh)");
    app.add_option("--format", format_, "output format (eaf: ELAN annotation document, labels: Audacity label track)")
        ->capture_default_str()->check(CLI::IsMember({"json", "csv", "text", "eaf", "labels"}));
    app.add_option("--media", media_, "with --format eaf: the media file the document links to (default: the input)")
        ->type_name("FILE");
    CLI::Option* report = app.add_option("--report", report_, "also write an SVG report of the (one) input file to FILE")
        ->type_name("FILE");
    app.add_option("--report-cells", report_options_.max_cells, "with --report: heat-map cells per side, at most")
        ->capture_default_str()->needs(report)->check(CLI::Range(1, 2000));
    app.add_option("--truth", truth_files_, "with --report: truth file(s) to draw and score against (as for eval)")
        ->needs(report)->allow_extra_args(false)->check(CLI::ExistingFile);
    CLI::Option* split = app.add_option("--split", split_folder_, "also write each segment as its own motion file in DIR")
        ->type_name("DIR");
    app.add_flag("--force", force_, "with --split: replace existing files")->needs(split);
    app.add_option("-o,--output", output_, "write the output to FILE (atomically) instead of stdout");
    app.add_flag("--timing", timing_, "add per-stage wall times (ms) to the JSON output");
    app.add_option("-j,--jobs", jobs_, "files processed in parallel (default: all cores)")->check(CLI::Range(1, 1024));
}

int SegmentCommand::run() {
    if (files_.empty()) throw UsageError("no input files given");
    const bool several = files_.size() > 1;
    if (several && (format_ == "eaf" || format_ == "labels"))
        throw UsageError("--format " + format_ + " describes one recording, got " + std::to_string(files_.size()) + " input files");
    if (several && !report_.empty())
        throw UsageError("--report draws one recording, got " + std::to_string(files_.size()) + " input files");
    if (!media_.empty() && format_ != "eaf") throw UsageError("--media only applies to --format eaf");
    mocapseg::validate(options_);
    try {
        if (!truth_files_.empty()) report_options_.truth = truth_of(files_.front(), truth_files_);
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << e.what() << "\n";
        return exit_failed;
    }

    std::vector<std::optional<mocapseg::Result>> results(files_.size());
    std::vector<std::string> errors(files_.size());
    parallel_for(files_.size(), jobs_, [&](std::size_t i) {
        try {
            results[i] = mocapseg::segment_file(files_[i], options_, input_);
        } catch (const mocapseg::Error& e) {
            errors[i] = e.what();
        } catch (const std::exception& e) {
            errors[i] = files_[i] + ": " + e.what();
        }
    });

    std::string out;
    if (format_ == "json" && several) out += "[\n";
    bool first = true;
    for (std::size_t i = 0; i < files_.size(); ++i) {
        if (!results[i]) continue;
        const mocapseg::Result& r = *results[i];
        if (format_ == "json") {
            if (several && !first) out += ",\n";
            out += mocapseg::to_json(r, options_, files_[i], timing_);
        } else if (format_ == "csv") {
            out += several ? with_input_column(mocapseg::to_csv(r), files_[i], first) : mocapseg::to_csv(r);
        } else if (format_ == "eaf") {
            out += mocapseg::to_eaf(r, media_.empty() ? files_[i] : media_);
        } else if (format_ == "labels") {
            out += mocapseg::to_labels(r);
        } else {
            out += mocapseg::to_text(r, files_[i]);
        }
        first = false;
    }
    if (format_ == "json" && several) out += "]\n";

    bool failed = false;
    for (const std::string& error : errors)
        if (!error.empty()) {
            std::cerr << "mocapseg-cli: " << error << "\n";
            failed = true;
        }
    if (first) return exit_failed;   // nothing succeeded: write no output at all
    try {
        // Everything that can be refused is checked before the first file is written.
        const std::string svg = report_.empty() ? "" : mocapseg::to_svg(*results.front(), options_, files_.front(), report_options_);
        if (!split_folder_.empty()) split_all(files_, results, split_folder_, force_);
        if (!report_.empty()) mocapseg::write_file_atomically(report_, svg);
        write_output(output_, out);
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << e.what() << "\n";
        return exit_failed;
    }
    return failed ? exit_failed : exit_ok;
}

}  // namespace cli
