// SPDX-License-Identifier: MIT
#include "commands.hpp"
#include "number_checks.hpp"

#include <mocapseg/detail/format.hpp>
#include <mocapseg/error.hpp>
#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/io/motion_format.hpp>
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <type_traits>

namespace cli {
namespace {

using Predictions = std::map<std::string, mocapseg::Prediction>;

// Where each trial's prediction came from, so that a second one for the same trial is refused rather
// than replacing the first without a word.
class Origins {
public:
    /// Throws UsageError if `trial` already has a prediction.
    void add(const std::string& trial, const std::string& where) {
        const auto [known, added] = origins_.emplace(trial, where);
        if (!added)
            throw UsageError("two predictions for trial '" + trial + "': " + known->second + " and " + where +
                             "; evaluate them in separate runs");
    }

private:
    std::map<std::string, std::string> origins_;
};

// The cut frames of a result: numbers, or objects with a "frame" (as mocapseg-cli writes them).
std::vector<long> cuts_from_json(const nlohmann::json& cuts, const std::string& where) {
    if (!cuts.is_array()) throw mocapseg::Error(where, "expected \"cuts\" to be a list of frame numbers");
    std::vector<long> frames;
    for (std::size_t i = 0; i < cuts.size(); ++i) {
        const nlohmann::json& cut = cuts[i].is_object() && cuts[i].contains("frame") ? cuts[i]["frame"] : cuts[i];
        if (!cut.is_number_integer() || cut.get<long>() < 1)
            throw mocapseg::Error(where, "cut " + std::to_string(i + 1) + " is not a frame number >= 1 (nor an "
                                         "object with one as \"frame\")");
        frames.push_back(cut.get<long>());
    }
    return frames;
}

// What eval assumes of results that do not say: --frames (0: the truth's count) and --fps.
struct ResultDefaults {
    long frames = 0;
    double fps = 120.0;
};

// A result of mocapseg-cli, or of another tool with as little as {"cuts": [frames]}: "frames" and
// "fps" are optional (then `defaults`), "segments" only serve frame accuracy.
mocapseg::Prediction prediction_from_json(const nlohmann::json& j, const std::string& where, const ResultDefaults& defaults) {
    if (!j.is_object() || !j.contains("cuts"))
        throw mocapseg::Error(where, "expected a mocapseg result or an object with \"cuts\": [frames], found " +
                                     std::string(j.is_object() ? "no \"cuts\"" : j.type_name()));
    mocapseg::Prediction p;
    p.cuts = cuts_from_json(j["cuts"], where);
    p.frames = j.value("frames", defaults.frames);
    p.fps = j.value("fps", defaults.fps);
    for (const auto& s : j.value("segments", nlohmann::json::array())) {
        mocapseg::Segment segment;
        segment.start_frame = s.at("start_frame").get<long>();
        segment.end_frame = s.at("end_frame").get<long>();
        // "cluster" of the paper method; results of mocapseg before 0.2 call it "label".
        segment.cluster = s.value("cluster", s.value("label", -1));
        p.segments.push_back(segment);
    }
    if (p.frames < 0 || !(p.fps > 0)) throw mocapseg::Error(where, "expected \"frames\" >= 0 and \"fps\" > 0");
    return p;
}

// A plain text list of cut frames: whole numbers separated by spaces, commas or line breaks; `#`
// starts a comment.
mocapseg::Prediction prediction_from_text(std::istream& in, const std::string& file, const ResultDefaults& defaults) {
    mocapseg::Prediction p;
    p.frames = defaults.frames;
    p.fps = defaults.fps;
    std::string line;
    for (long number = 1; std::getline(in, line); ++number) {
        line = line.substr(0, line.find('#'));
        std::replace(line.begin(), line.end(), ',', ' ');
        std::istringstream words(line);
        for (std::string word; words >> word;) {
            long frame = 0;
            const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), frame);
            if (error != std::errc() || end != word.data() + word.size() || frame < 1)
                throw mocapseg::Error(file, number, "expected cut frame numbers >= 1 (a mocapseg result, JSON with "
                                                    "\"cuts\", or a text list of frames), found '" + word + "'");
            p.cuts.push_back(frame);
        }
    }
    return p;
}

// Reads a file of predicted cuts: a mocapseg-cli result (one JSON object or an array of them), JSON
// with only "cuts" (e.g. from ruptures), or a text list of cut frames. A result's trial is the name of
// its "input", else the file's name. A batch's entry for a file that failed ({"input", "error"}) is
// added to `failures` as "WHERE: INPUT failed: ERROR".
void read_results(const std::string& file, Predictions& predictions, Origins& origins, std::vector<std::string>& failures,
                  const ResultDefaults& defaults) {
    std::error_code ec;
    if (std::filesystem::is_directory(file, ec))
        throw mocapseg::Error(file, "is a directory; expected a result file or a motion file (.amc, .bvh)");
    std::ifstream in(file);
    if (!in) throw mocapseg::Error(file, "cannot open result file");
    char first = 0;
    while (in.get(first) && std::isspace(static_cast<unsigned char>(first))) {}
    in.clear();
    in.seekg(0);
    if (first != '{' && first != '[') {
        origins.add(mocapseg::trial_name(file), file);
        predictions[mocapseg::trial_name(file)] = prediction_from_text(in, file, defaults);
        return;
    }
    try {
        const nlohmann::json document = nlohmann::json::parse(in);
        const auto add = [&](const nlohmann::json& result, const std::string& where) {
            const std::string input = result.is_object() && result.contains("input") && result["input"].is_string()
                                          ? result["input"].get<std::string>()
                                          : file;
            if (result.is_object() && result.contains("error") && !result.contains("cuts")) {
                const nlohmann::json& error = result["error"];
                failures.push_back(where + ": " + input + " failed: " + (error.is_string() ? error.get<std::string>() : error.dump()));
                return;
            }
            origins.add(mocapseg::trial_name(input), where + (input != file ? " (" + input + ")" : ""));
            predictions[mocapseg::trial_name(input)] = prediction_from_json(result, where, defaults);
        };
        if (document.is_array() && !document.empty() && !document.front().is_number())
            for (std::size_t i = 0; i < document.size(); ++i) add(document[i], file + " result " + std::to_string(i + 1));
        else if (document.is_array())
            add(nlohmann::json{{"cuts", document}}, file);
        else
            add(document, file);
    } catch (const nlohmann::json::parse_error& e) {
        throw mocapseg::Error(file, "not valid JSON (byte " + std::to_string(e.byte) + ")");
    } catch (const nlohmann::json::exception& e) {
        throw mocapseg::Error(file, "a segment lacks start_frame, end_frame or label, or one is not a number");
    }
}

// A metric in the table: `decimals` after the point and `unit`, or "-" when it could not be computed.
std::string number(double value, int decimals, const char* unit = "") {
    return std::isnan(value) ? "-" : mocapseg::detail::fixed(value, decimals) + unit;
}

std::string table(const mocapseg::Evaluation& evaluation, double tolerance_s) {
    char header[256];
    std::snprintf(header, sizeof header, "%-8s %7s %9s %7s %7s %7s %6s %6s %9s %9s %8s %8s\n", "trial", "frames",
                  "cuts p/t", "A", "a", "e", "P", "R", "F1 0s", ("F1 " + mocapseg::detail::shortest(tolerance_s) + "s").c_str(),
                  "offset", "frameacc");
    std::string out = header;
    const auto row = [&](const std::string& name, const mocapseg::TrialMetrics& m) {
        char line[256];
        std::snprintf(line, sizeof line, "%-8s %7ld %9s %7s %7s %7s %6s %6s %9s %9s %8s %8s\n", name.c_str(), m.frames,
                      (std::to_string(m.predicted_cuts) + "/" + std::to_string(m.truth_cuts)).c_str(),
                      number(m.accuracy, 4).c_str(), number(m.false_alarm, 4).c_str(),
                      number(m.missed, 4).c_str(), number(m.tolerant.precision, 3).c_str(),
                      number(m.tolerant.recall, 3).c_str(), number(m.strict.f1, 3).c_str(),
                      number(m.tolerant.f1, 3).c_str(), number(m.tolerant.mean_offset_s, 2, "s").c_str(),
                      number(m.frame_accuracy, 3).c_str());
        out += line;
    };
    for (const auto& t : evaluation.trials) row(t.trial, t.metrics);
    if (evaluation.trials.size() > 1) row("mean", evaluation.mean);
    return out;
}

// The fields of TrialMetrics or CutScores under their short names (the paper's A, a, e); a metric
// that could not be computed is null.
template <class Metrics>
nlohmann::ordered_json metrics_json(const Metrics& m) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    Metrics::fields([&](auto member, const mocapseg::MetricField& field) {
        const auto& value = m.*member;
        using Value = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<Value, mocapseg::CutScores>) j[field.short_name()] = metrics_json(value);
        else if constexpr (std::is_floating_point_v<Value>)
            j[field.short_name()] = std::isnan(value) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(value);
        else j[field.short_name()] = value;
    });
    return j;
}

std::string json(const mocapseg::Evaluation& evaluation, double tolerance_s) {
    nlohmann::ordered_json j;
    j["tolerance_s"] = tolerance_s;
    j["trials"] = nlohmann::ordered_json::array();
    for (const auto& t : evaluation.trials) {
        nlohmann::ordered_json row = metrics_json(t.metrics);
        row["trial"] = t.trial;
        j["trials"].push_back(row);
    }
    j["mean"] = metrics_json(evaluation.mean);
    // File names need not be UTF-8, JSON must be: such bytes become U+FFFD rather than an exception.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace

void EvalCommand::add_to(CLI::App& app) {
    command_ = app.add_subcommand("eval", "score segmentations against human-marked cuts (A = 1 - a - e, P/R/F1, frame accuracy)");
    add_pipeline_options(*command_, options_, input_);
    command_->add_option("--truth", truth_files_, "truth file(s): barbic2004.tsv, aca_labels.tsv or ACA's mocap.txt; several are merged")
        ->required()->allow_extra_args(false);
    command_->add_option("--tolerance", tolerance_s_, "seconds a truth interval is widened by for the tolerant F1")
        ->capture_default_str()->check(a_number)->check(CLI::Range(0.0, 3600.0));
    command_->add_option("--format", format_, "output format")->capture_default_str()->check(CLI::IsMember({"table", "json"}));
    command_->add_option("--frames", frames_, "frame count of results that give none (default: the truth's)")
        ->check(CLI::Range(1L, 1L << 40));
    command_->add_option("-o,--output", output_, "write the output to FILE (atomically) instead of stdout (-)");
    command_->add_option("-j,--jobs", jobs_, "motion files segmented in parallel (default: all cores)")->check(CLI::Range(1, 1024));
    command_->add_option("predictions", predictions_,
                         "mocapseg-cli JSON results, JSON {\"cuts\": [frames]}, text lists of cut frames, or .amc/.bvh "
                         "files to segment now")
        ->required();
}

int EvalCommand::run() {
    choose_method(*command_, options_);
    mocapseg::validate(options_);
    mocapseg::validate(input_);
    if (output_ == "-") output_.clear();   // "-" is standard output
    for (const std::string& file : predictions_) mocapseg::check_applies(input_, mocapseg::motion_format(file), file);
    mocapseg::TruthSet truth;
    Predictions predictions;
    bool failed = false;
    bool usage_failed = false;
    try {
        if (!output_.empty()) mocapseg::check_outputs(files_read(predictions_, input_, truth_files_), {output_});
        for (const std::string& file : truth_files_) truth = mocapseg::merge_truth(std::move(truth), mocapseg::read_truth(file));
        std::vector<std::string> motions;
        Origins origins;
        std::vector<std::string> failures;   // a batch's entries for files that failed
        for (const std::string& file : predictions_) {
            if (mocapseg::motion_format(file)) motions.push_back(file);
            else read_results(file, predictions, origins, failures, {frames_, input_.fps > 0 ? input_.fps : 120.0});
        }
        for (const std::string& motion : motions) origins.add(mocapseg::trial_name(motion), motion);   // before the work
        for (const std::string& failure : failures) std::cerr << "mocapseg-cli: " << failure << "\n";
        failed = !failures.empty();
        std::vector<std::optional<mocapseg::Prediction>> segmented(motions.size());
        std::vector<std::string> errors(motions.size());
        std::vector<char> usage(motions.size(), 0);   // the error is a usage error (mocapseg::OptionError)
        parallel_for(motions.size(), jobs_, [&](std::size_t i) {
            try {
                segmented[i] = mocapseg::to_prediction(mocapseg::segment_file(motions[i], options_, input_));
            } catch (const mocapseg::Error& e) {
                errors[i] = e.what();
                usage[i] = dynamic_cast<const mocapseg::OptionError*>(&e) != nullptr;
            } catch (const std::exception& e) {  // e.g. std::bad_alloc: still name the file
                errors[i] = motions[i] + ": " + e.what();
            }
            release_freed_memory();
        });
        for (std::size_t i = 0; i < motions.size(); ++i) {
            if (segmented[i]) predictions[mocapseg::trial_name(motions[i])] = *segmented[i];
            else {
                std::cerr << failure_line(errors[i], usage[i]) << "\n";
                failed = true;
                usage_failed = usage_failed || usage[i];
            }
        }
        if (predictions.empty()) return exit_status(failed, usage_failed);
        const mocapseg::Evaluation evaluation = mocapseg::evaluate(predictions, truth, {tolerance_s_});
        write_output(output_, format_ == "json" ? json(evaluation, tolerance_s_) : table(evaluation, tolerance_s_));
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << with_flags(e.what()) << "\n";
        return exit_failed;
    }
    return exit_status(failed, usage_failed);
}

}  // namespace cli
