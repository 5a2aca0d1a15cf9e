// SPDX-License-Identifier: MIT
// `mocapseg-cli eval`: its flags; predictions read from result files or made now from motion files
// (in parallel), scored against the merged truth files.
#include "commands.hpp"
#include "evaluation_output.hpp"
#include "number_checks.hpp"
#include "predictions.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/io/motion_format.hpp>
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <iostream>
#include <optional>

namespace cli {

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
        write_output(output_, format_ == "json" ? evaluation_json(evaluation, tolerance_s_) : evaluation_table(evaluation, tolerance_s_));
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << with_flags(e.what()) << "\n";
        return exit_failed;
    }
    return exit_status(failed, usage_failed);
}

}  // namespace cli
