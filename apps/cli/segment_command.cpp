// SPDX-License-Identifier: MIT
// The default command: its flags, the checks made before anything is read, the files segmented in
// parallel with each one's output in input order, and the outputs committed together.
#include "batch_output.hpp"
#include "commands.hpp"
#include "split_staging.hpp"
#include "stdin_copy.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/io/behaviour_names.hpp>
#include <mocapseg/io/motion_format.hpp>
#include <mocapseg/outputs/formats.hpp>
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/outputs/report.hpp>
#include <mocapseg/outputs/split.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <optional>

namespace cli {

namespace fs = std::filesystem;

/// What the checks before reading found, and what the outputs need of it.
struct SegmentCommand::Plan {
    std::vector<std::string> read;      // every file the run reads: no output may replace one
    std::vector<std::string> targets;   // -o and --report files
    std::vector<std::optional<mocapseg::FileStamp>> stamps;   // for --split: the inputs as read
    std::vector<std::string> names;     // --behaviour-names
};

namespace {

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

// One file's outcome, kept until its turn in the output.
struct Done {
    bool ready = false;
    std::optional<mocapseg::Segmentation> segmentation;
    mocapseg::StageTimes times;
    std::string error;
    bool usage = false;   // the error is a usage error (mocapseg::OptionError)
};

}  // namespace

void SegmentCommand::add_to(CLI::App& app) {
    app_ = &app;
    add_pipeline_options(app, options_, input_);
    app.add_option("files", files_, "motion files (.amc, .bvh, .fbx, .gltf, .glb, .dae); - reads standard input (with --input-format)");
    app.add_option("--input-format", input_format_, "the format of standard input (-)")->check(CLI::IsMember({"amc", "bvh"}));
    app.add_option("--format", format_, "output format (eaf: ELAN annotation document, labels: Audacity label track)")
        ->capture_default_str()->check(CLI::IsMember({"json", "csv", "text", "eaf", "labels"}));
    app.add_option("--media", media_, "with --format eaf: the video or audio the document links to (default: none)")
        ->type_name("FILE");
    CLI::Option* report = app.add_option("--report", report_, "also write an SVG report of the (one) input file to FILE (- for stdout, with -o FILE)")
        ->type_name("FILE");
    app.add_option("--report-cells", report_options_.max_cells, "with --report: heat-map cells per side, at most")
        ->capture_default_str()->needs(report)->check(CLI::Range(1, 2000));
    app.add_option("--truth", truth_files_, "with --report: truth file(s) to draw and score against (as for eval)")
        ->needs(report)->allow_extra_args(false)->check(CLI::ExistingFile);
    CLI::Option* split = app.add_option("--split", split_folder_,
                                        "also write each segment as its own motion file in DIR, named "
                                        "TRIAL_segNN_BEHAVIOUR_FIRST-LAST")
        ->type_name("DIR");
    app.add_flag("--force", force_, "with --split: replace existing files")->needs(split);
    app.add_flag("--shared-behaviours", shared_behaviours_,
                 "name the behaviours of all input files in one space (B3 is the same motion in every file)");
    app.add_option("--behaviour-names", behaviour_names_, "name behaviours from FILE (lines 'B<id> name') instead of B0, B1 ...")
        ->type_name("FILE");
    app.add_option("-o,--output", output_, "write the output to FILE (atomically) instead of stdout (-)");
    app.add_flag("--timing", timing_, "add per-stage wall times (ms) to the JSON output");
    app.add_option("-j,--jobs", jobs_, "files processed in parallel (default: all cores)")->check(CLI::Range(1, 1024));
    add_progress_flags(app, progress_);
}

void SegmentCommand::check_usage() {
    if (files_.empty()) throw UsageError("no input files given");
    const auto dashes = std::count(files_.begin(), files_.end(), "-");
    if (dashes > 1) throw UsageError("standard input (-) can be read once, got it " + std::to_string(dashes) + " times");
    if (dashes == 1 && input_format_.empty()) throw UsageError("reading standard input (-) needs --input-format amc|bvh");
    if (dashes == 1 && input_format_ == "amc" && input_.asf.empty())
        throw UsageError("reading AMC from standard input (-) needs --asf FILE: no folder to find the skeleton in");
    if (dashes == 0 && !input_format_.empty()) throw UsageError("--input-format only applies to standard input (-)");
    if (dashes == 1 && !split_folder_.empty())
        throw UsageError("--split reads its input again for the pieces, which standard input (-) cannot be; save it to a file first");
    mocapseg::validate(input_);
    for (const std::string& file : files_)
        mocapseg::check_applies(input_, mocapseg::motion_format(file == "-" ? "-." + input_format_ : file),
                                file == "-" ? "<stdin>" : file);
    for (const std::string& file : files_)   // `--joints lfemur rfemur take.amc` leaves rfemur here
        if (file != "-" && !mocapseg::motion_format(file) && file.find('/') == std::string::npos && !fs::exists(file))
            throw UsageError("'" + file + "' is no motion file; if it is a joint, --joints takes one comma-separated "
                             "argument: --joints lfemur,rfemur");
    const bool several = files_.size() > 1;
    if (several && (format_ == "eaf" || format_ == "labels"))
        throw UsageError("--format " + format_ + " describes one recording, got " + std::to_string(files_.size()) + " input files");
    if (several && !report_.empty())
        throw UsageError("--report draws one recording, got " + std::to_string(files_.size()) + " input files");
    if (!media_.empty() && format_ != "eaf") throw UsageError("--media only applies to --format eaf");
    choose_method(*app_, options_);
    if (output_ == "-") output_.clear();   // "-" is standard output, as it is standard input for inputs
    if (report_ == "-" && output_.empty())
        throw UsageError("--report - and the results would both go to standard output; write the results with -o FILE");
    if (timing_ && format_ != "json") throw UsageError("--timing only applies to --format json, got --format " + format_);
    mocapseg::validate(options_);
}

// No output may replace a file the run reads, or another output, and every output's folder must take
// it: all checked before any input is segmented, so that a refusal costs nothing and writes nothing.
SegmentCommand::Plan SegmentCommand::plan_outputs() {
    Plan plan;
    plan.read = files_read(files_, input_, truth_files_);
    if (!behaviour_names_.empty()) plan.read.push_back(behaviour_names_);
    for (const std::string* target : {&output_, &report_})
        if (!target->empty() && *target != "-") plan.targets.push_back(*target);
    plan.stamps.resize(files_.size());
    mocapseg::check_outputs(plan.read, plan.targets);
    if (!split_folder_.empty()) {
        mocapseg::check_output_directory(split_folder_);
        for (std::size_t i = 0; i < files_.size(); ++i) {
            mocapseg::check_splittable(files_[i]);
            try {
                plan.stamps[i] = mocapseg::stamp_of(files_[i]);
            } catch (const mocapseg::Error&) {  // reading it will say why
                continue;
            }
            if (!plan.stamps[i]->regular)
                throw mocapseg::Error(files_[i], "cannot split: expected a regular file (it is read again for the "
                                                 "pieces), found a pipe or device");
        }
    }
    if (!truth_files_.empty()) report_options_.truth = truth_of(files_.front(), truth_files_);
    if (!behaviour_names_.empty()) plan.names = mocapseg::read_behaviour_names(behaviour_names_);
    return plan;
}

int SegmentCommand::run() {
    check_usage();
    std::optional<StdinCopy> stdin_copy;
    std::vector<std::string> paths = files_;   // what is read: "-" is its copy
    for (std::string& path : paths)
        if (path == "-") path = stdin_copy.emplace(input_format_).path();
    Plan plan;
    try {
        plan = plan_outputs();
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << with_flags(e.what()) << "\n";
        return exit_failed;
    }

    const bool several = files_.size() > 1;
    const std::vector<mocapseg::Parameter> parameters = mocapseg::parameters(options_);
    BatchOutput out(format_, several, parameters, timing_, media_);
    // Writes that can be refused (--split targets, --report) are all checked before any output is
    // written, so then the outputs wait for the end; otherwise each file's output goes to stdout as
    // soon as it and every file before it are done, and its memory is released. Shared behaviours are
    // named once every file is done; until then only each file's segments and their summaries wait.
    const bool stream = output_.empty() && split_folder_.empty() && report_.empty() && !shared_behaviours_;
    std::vector<Done> done(files_.size());
    Progress progress(progress_, input_sizes(paths), stderr_is_terminal());
    Segments segments(files_.size());             // for --split
    std::optional<mocapseg::Segmentation> first;  // for --report
    mocapseg::Trace report_trace;
    std::mutex mutex;
    std::size_t next_out = 0;
    bool failed = false;
    bool usage_failed = false;   // a file's error was a usage error: exit 2
    bool stdout_failed = false;
    std::string pending;   // formatted, not yet written

    // Formats file i's outcome; called under `mutex`, in input order.
    const auto emit = [&](std::size_t i) {
        Done& d = done[i];
        if (!d.segmentation) {
            const std::string error = with_flags(d.error);
            progress.print_line(failure_line(d.error, d.usage));
            failed = true;
            usage_failed = usage_failed || d.usage;
            out.add_error(files_[i], error);
            return;
        }
        d.segmentation->behaviour_names = plan.names;
        out.add_result(files_[i], *d.segmentation, &d.times);
        if (!split_folder_.empty()) {
            mocapseg::Segmentation& pieces = segments[i].emplace();
            pieces.segments = d.segmentation->segments;
            pieces.behaviour_names = d.segmentation->behaviour_names;
        }
        if (!report_.empty()) first = std::move(d.segmentation);
        d = Done{};
    };

    parallel_for(files_.size(), jobs_, [&](std::size_t i) {
        Done d;
        mocapseg::Trace timing(/*keep_band=*/false);
        mocapseg::Observer* observer = progress.watch(i, !report_.empty() ? &report_trace : timing_ ? &timing : nullptr);
        try {
            d.segmentation = mocapseg::segment_file(paths[i], options_, input_, observer);
            if (!report_.empty()) d.times = report_trace.times;
            else if (timing_) d.times = timing.times;
        } catch (const mocapseg::Error& e) {
            d.error = stdin_copy ? stdin_copy->named(e.what()) : e.what();
            d.usage = dynamic_cast<const mocapseg::OptionError*>(&e) != nullptr;
        } catch (const std::exception& e) {
            d.error = files_[i] + ": " + e.what();
        }
        release_freed_memory();
        progress.done(i);
        const std::lock_guard<std::mutex> lock(mutex);
        done[i] = std::move(d);
        done[i].ready = true;
        if (shared_behaviours_) return;
        while (next_out < files_.size() && done[next_out].ready) emit(next_out++);
        pending += out.take();
        if (stream && !pending.empty() && !stdout_failed) {
            progress.clear_line();
            std::cout << pending << std::flush;
            stdout_failed = !std::cout;
            pending.clear();
        }
    });

    if (shared_behaviours_) {
        std::vector<mocapseg::Segmentation*> batch;
        for (Done& d : done)
            if (d.segmentation) batch.push_back(&*d.segmentation);
        mocapseg::group_behaviours(batch, options_.behaviours);
        while (next_out < files_.size()) emit(next_out++);
    }
    if (!out.placed_any()) return exit_status(failed, usage_failed);    // nothing to show: write no output at all
    out.finish();
    pending += out.take();
    try {
        if (stdout_failed) throw mocapseg::Error("<stdout>", "cannot write output");
        // Every output file is staged complete before the first is renamed into place, so that a
        // failure anywhere leaves them all as they were.
        mocapseg::OutputSet outputs;
        if (!split_folder_.empty())
            stage_splits(files_, segments, plan.stamps, split_folder_, force_, input_.asf, plan.read, plan.targets, outputs);
        std::string svg;
        if (!report_.empty()) svg = mocapseg::to_svg(*first, report_trace, parameters, files_.front(), report_options_);
        if (!report_.empty() && report_ != "-") outputs.add(report_, std::move(svg));
        if (!output_.empty()) outputs.add(output_, pending);
        outputs.commit();
        if (output_.empty()) write_output(output_, pending);
        if (report_ == "-") write_output("", svg);
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << with_flags(e.what()) << "\n";
        return exit_failed;
    }
    return exit_status(failed, usage_failed);
}

}  // namespace cli
