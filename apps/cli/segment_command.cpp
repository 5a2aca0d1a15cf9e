// SPDX-License-Identifier: MIT
#include "commands.hpp"
#include "number_checks.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/io/behaviour_names.hpp>
#include <mocapseg/io/motion_format.hpp>
#include <mocapseg/outputs/atomic_file.hpp>
#include <mocapseg/outputs/formats.hpp>
#include <mocapseg/outputs/output_plan.hpp>
#include <mocapseg/outputs/report.hpp>
#include <mocapseg/outputs/split.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace cli {

namespace fs = std::filesystem;

namespace {

// The --help group of a field that only one method uses.
std::string method_group(mocapseg::Method method) {
    return method == mocapseg::Method::paper ? "Options of the paper method (any of them selects --method paper)"
                                             : "Options of the kernel method (the default)";
}

}  // namespace

void add_pipeline_options(CLI::App& app, mocapseg::Options& o, mocapseg::InputOptions& input) {
    const std::map<std::string, mocapseg::Method> methods{{"kernel", mocapseg::Method::kernel}, {"paper", mocapseg::Method::paper}};
    std::string paper_flags;   // from the one field list, so that --help names every one
    mocapseg::Options::fields(o, [&paper_flags](const auto&, const mocapseg::OptionField& field) {
        if (mocapseg::method_of(field) == mocapseg::Method::paper)
            paper_flags += (paper_flags.empty() ? "--" : ", --") + std::string(field.flag);
    });
    app.add_option("--method", o.method,
                   "kernel: kernel change points, durations in seconds (the default); paper: Hu et al. exactly as "
                   "published, also chosen by any option of its own (" + paper_flags + "). An option of the "
                   "method not chosen is a usage error")
        ->transform(CLI::CheckedTransformer(methods))->default_str(mocapseg::method_name(o.method));
    // One flag per field of the options' one list; validate() checks the values (exit 2 if one cannot work).
    mocapseg::Options::fields(o, [&app](auto& value, const mocapseg::OptionField& field) {
        const std::string rule = *field.rule ? std::string(" (") + field.rule + ")" : "";
        CLI::Option* option = app.add_option(std::string("--") + field.flag, value, field.help + rule)->capture_default_str();
        if (const std::optional<mocapseg::Method> method = mocapseg::method_of(field)) option->group(method_group(*method));
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_integral_v<T>) option->check(whole_number<T>());
    });
    app.add_option("--fps", input.fps, "frame rate override (AMC default 120, BVH from Frame Time); FBX/glTF/Collada are sampled at it")
        ->check(a_number)->check(CLI::Range(mocapseg::min_fps_override, mocapseg::max_fps_override));
    app.add_option("--animation", input.animation, "the animation of an FBX/glTF/Collada scene, NAME or INDEX (default: the only one)");
    app.add_option("--asf", input.asf, "ASF skeleton for AMC input (default: SS.asf beside SS_TT.amc)");
    app.add_option("--joint-map", input.joint_map, "BVH joint map file: lines 'feature_joint bvh_joint'");
    // One argument (a list spread over several would swallow the input files after it), split at
    // commas and spaces, so "lfemur,rfemur" and "lfemur rfemur" are the same list.
    app.add_option_function<std::string>("--joints", [&input](std::string list) {
        std::replace(list.begin(), list.end(), ',', ' ');
        std::istringstream words(list);
        input.joints.assign(std::istream_iterator<std::string>(words), std::istream_iterator<std::string>());
        if (input.joints.empty()) throw CLI::ValidationError("--joints", "expected at least one joint name");
    }, "feature joints, comma- or space-separated in one argument (default: the paper's 14)")->type_name("JOINT,JOINT,...");
}

void choose_method(const CLI::App& app, mocapseg::Options& options) {
    const std::optional<mocapseg::Method> chosen =
        app.get_option("--method")->count() > 0 ? std::optional(options.method) : std::nullopt;
    options.method = mocapseg::method_for(chosen, [&app](const mocapseg::OptionField& field) {
        return app.get_option(std::string("--") + field.flag)->count() > 0;
    });
}

void write_output(const std::string& path, const std::string& content) {
    if (!path.empty()) return mocapseg::write_file_atomically(path, content);
    std::cout << content << std::flush;
    if (!std::cout) throw mocapseg::Error("<stdout>", "cannot write output");
}

int exit_status(bool failed, bool usage_failed) { return usage_failed ? exit_usage : failed ? exit_failed : exit_ok; }

std::string failure_line(const std::string& message, bool usage) {
    return "mocapseg-cli: " + with_flags(message) + (usage ? " (run with --help for usage)" : "");
}

std::string with_flags(const std::string& message) {
    static const std::string mark = "option '";
    std::string out;
    std::size_t from = 0;
    for (std::size_t at; (at = message.find(mark, from)) != std::string::npos;) {
        const std::size_t name = at + mark.size();
        const std::size_t end = message.find('\'', name);
        if (end == std::string::npos) break;
        std::string flag = message.substr(name, end - name);
        std::replace(flag.begin(), flag.end(), '_', '-');   // asf, joint_map, force: flag = key
        const mocapseg::Options options;
        mocapseg::Options::fields(options, [&](const auto&, const mocapseg::OptionField& field) {
            if (message.compare(name, end - name, field.key) == 0) flag = field.flag;
        });
        out += message.substr(from, at - from) + "--" + flag;
        from = end + 1;
    }
    return out + message.substr(from);
}

void release_freed_memory() {
#ifdef __GLIBC__
    malloc_trim(0);
#endif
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

// Every file the run reads: the inputs, their skeletons, the joint map and the truth files.
std::vector<std::string> files_read(const std::vector<std::string>& files, const mocapseg::InputOptions& input,
                                    const std::vector<std::string>& truth_files) {
    std::vector<std::string> read = files;
    if (!input.asf.empty()) read.push_back(input.asf);
    if (!input.joint_map.empty()) read.push_back(input.joint_map);
    read.insert(read.end(), truth_files.begin(), truth_files.end());
    if (input.asf.empty())
        for (const std::string& file : files) {
            try {
                if (mocapseg::motion_format(file) == mocapseg::MotionFormat::amc) read.push_back(mocapseg::find_skeleton(file));
            } catch (const mocapseg::Error&) {  // reading the input will say so
            }
        }
    return read;
}

namespace {

// `field` as one CSV field (RFC 4180): quoted, with its quotes doubled, when it holds a comma, a
// quote or a line break; as it is otherwise.
std::string csv_field(const std::string& field) {
    if (field.find_first_of(",\"\r\n") == std::string::npos) return field;
    std::string quoted = "\"";
    for (const char c : field) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

// A batch's CSV: each file's rows after an input column, and an error column, empty but for the one
// row that keeps a failed file's place.
std::string with_input_column(const std::string& csv, const std::string& input, bool header) {
    std::stringstream in(csv);
    std::string out;
    std::string line;
    std::getline(in, line);
    if (header) out += "input," + line + ",error\n";
    const std::string field = csv_field(input);
    while (std::getline(in, line)) out += field + "," + line + ",\n";
    return out;
}

std::string csv_error_row(const std::string& input, const std::string& error, bool header) {
    const std::string csv = mocapseg::to_csv(mocapseg::Segmentation{});
    const std::string columns = csv.substr(0, csv.find('\n'));   // the columns of a result's rows
    std::string quoted = "\"";
    for (const char c : error) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return (header ? "input," + columns + ",error\n" : "") + csv_field(input) + "," +
           std::string(static_cast<std::size_t>(std::count(columns.begin(), columns.end(), ',') + 1), ',') + quoted + "\"\n";
}

// A batch's JSON entry for a file that failed, in its place: {"input": ..., "error": ...}.
std::string json_error(const std::string& input, const std::string& error) {
    const nlohmann::ordered_json entry{{"input", input}, {"error", error}};
    return entry.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

// For --split, per input: its segments and their behaviours' names (what the pieces are named by).
using Segments = std::vector<std::optional<mocapseg::Segmentation>>;

// Standard input ("-") copied to stdin.amc or stdin.bvh in a private temporary folder: the readers
// stream files, and reading stops at the first error either way. Removed when the command ends or a
// signal ends it.
class StdinCopy {
public:
    explicit StdinCopy(const std::string& format) : folder_("mocapseg-stdin-") {
        path_ = (folder_.path() / ("stdin." + format)).string();
        std::ofstream out(path_, std::ios::binary);
        std::vector<char> buffer(1 << 20);
        long line = 1;
        while (std::cin.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || std::cin.gcount() > 0) {
            const auto end = buffer.begin() + std::cin.gcount();
            // Binary input (cat /dev/zero) would be copied until the disk is full; the readers would
            // refuse it at its first NUL anyway, so the copy does, at once.
            const auto nul = std::find(buffer.begin(), end, '\0');
            line += static_cast<long>(std::count(buffer.begin(), nul, '\n'));
            if (nul != end) throw mocapseg::Error("<stdin>", line, "expected text, found a NUL byte (binary data?)");
            out.write(buffer.data(), std::cin.gcount());
        }
        if (!out || std::cin.bad()) throw mocapseg::Error("<stdin>", "cannot copy it to " + path_);
    }

    const std::string& path() const { return path_; }
    /// `message` naming standard input where it names the copy.
    std::string named(std::string message) const {
        for (std::size_t at; (at = message.find(path_)) != std::string::npos;) message.replace(at, path_.size(), "<stdin>");
        return message;
    }

private:
    mocapseg::TemporaryFolder folder_;   // removed with the copy, also when a signal ends the run
    std::string path_;
};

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

// The pieces of every input (and, beside AMC pieces, their skeleton), staged in `outputs`. Every
// target is checked before any is written: against existing files (unless `force`), against each
// other, the inputs and the other outputs.
void stage_splits(const std::vector<std::string>& files, const Segments& segments,
                  const std::vector<std::optional<mocapseg::FileStamp>>& stamps, const std::string& folder, bool force,
                  const std::string& asf, const std::vector<std::string>& read, std::vector<std::string> targets,
                  mocapseg::OutputSet& outputs) {
    std::vector<std::string> pieces;
    for (std::size_t i = 0; i < files.size(); ++i)
        if (segments[i]) {
            const std::vector<std::string> paths = mocapseg::split_paths(files[i], *segments[i], folder);
            pieces.insert(pieces.end(), paths.begin(), paths.end());
        }
    if (!force) mocapseg::require_absent(pieces);
    std::vector<std::string> sorted = pieces;
    std::sort(sorted.begin(), sorted.end());
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice != sorted.end())
        throw mocapseg::Error(*twice, "would be written for two inputs; split inputs with the same trial name separately");
    targets.insert(targets.end(), pieces.begin(), pieces.end());
    // The skeleton goes beside AMC pieces, so each one segments as it is; once per subject.
    std::vector<std::string> split, skeletons;
    for (std::size_t i = 0; i < files.size(); ++i)
        if (segments[i]) {
            const bool amc = mocapseg::motion_format(files[i]) == mocapseg::MotionFormat::amc;
            split.push_back(files[i]);
            skeletons.push_back(!amc ? "" : asf.empty() ? mocapseg::find_skeleton(files[i]) : asf);
        }
    skeletons = mocapseg::split_skeletons(split, skeletons, folder);
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);   // checked to be creatable before the work
    if (ec) throw mocapseg::Error(folder, "cannot create output directory: " + ec.message());
    mocapseg::check_outputs(read, targets);
    for (std::size_t i = 0, piece = 0; i < files.size(); ++i)
        if (segments[i])
            for (mocapseg::AtomicFile& file :
                 mocapseg::stage_split(files[i], *segments[i], folder, {force, skeletons[piece++], stamps[i]}))
                outputs.add(std::move(file));
}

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

int SegmentCommand::run() {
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
    for (const std::string& file : files_)   // before standard input is read
        mocapseg::check_applies(input_, mocapseg::motion_format(file == "-" ? "-." + input_format_ : file),
                                file == "-" ? "<stdin>" : file);
    std::optional<StdinCopy> stdin_copy;
    std::vector<std::string> paths = files_;   // what is read: "-" is its copy
    for (std::string& path : paths)
        if (path == "-") path = stdin_copy.emplace(input_format_).path();
    for (const std::string& file : paths)   // `--joints lfemur rfemur take.amc` leaves rfemur here
        if (!mocapseg::motion_format(file) && file.find('/') == std::string::npos && !fs::exists(file))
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
    const bool report_to_stdout = report_ == "-";
    if (report_to_stdout && output_.empty())
        throw UsageError("--report - and the results would both go to standard output; write the results with -o FILE");
    if (timing_ && format_ != "json") throw UsageError("--timing only applies to --format json, got --format " + format_);
    mocapseg::validate(options_);
    // No output may replace a file the run reads, or another output, and every output's folder must
    // take it: all checked before anything is read, so that a refusal costs nothing and writes nothing.
    std::vector<std::string> read = files_read(files_, input_, truth_files_);
    if (!behaviour_names_.empty()) read.push_back(behaviour_names_);
    std::vector<std::string> targets;
    for (const std::string* target : {&output_, &report_})
        if (!target->empty() && *target != "-") targets.push_back(*target);
    std::vector<std::optional<mocapseg::FileStamp>> stamps(files_.size());   // for --split: the files as read
    std::vector<std::string> names;
    try {
        mocapseg::check_outputs(read, targets);
        if (!split_folder_.empty()) {
            mocapseg::check_output_directory(split_folder_);
            for (std::size_t i = 0; i < files_.size(); ++i) {
                mocapseg::check_splittable(files_[i]);
                try {
                    stamps[i] = mocapseg::stamp_of(files_[i]);
                } catch (const mocapseg::Error&) {  // reading it will say why
                    continue;
                }
                if (!stamps[i]->regular)
                    throw mocapseg::Error(files_[i], "cannot split: expected a regular file (it is read again for the "
                                                     "pieces), found a pipe or device");
            }
        }
        if (!truth_files_.empty()) report_options_.truth = truth_of(files_.front(), truth_files_);
        if (!behaviour_names_.empty()) names = mocapseg::read_behaviour_names(behaviour_names_);
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << with_flags(e.what()) << "\n";
        return exit_failed;
    }

    const std::vector<mocapseg::Parameter> parameters = mocapseg::parameters(options_);
    // Writes that can be refused (--split targets, --report) are all checked before any output is
    // written, so then the outputs wait for the end; otherwise each file's output goes to stdout as
    // soon as it and every file before it are done, and its memory is released. Shared behaviours are
    // named once every file is done; until then only each file's segments and their summaries wait.
    const bool stream = output_.empty() && split_folder_.empty() && report_.empty() && !shared_behaviours_;
    struct Done {
        bool ready = false;
        std::optional<mocapseg::Segmentation> segmentation;
        mocapseg::StageTimes times;
        std::string error;
        bool usage = false;   // the error is a usage error (mocapseg::OptionError)
    };
    std::vector<Done> done(files_.size());
    Progress progress(progress_, input_sizes(paths), stderr_is_terminal());
    Segments segments(files_.size());          // for --split
    std::optional<mocapseg::Segmentation> first;  // for --report
    mocapseg::Trace report_trace;
    std::mutex mutex;
    std::size_t next_out = 0;
    std::string out;                          // formatted, not yet written
    bool placed_any = false;                  // a file's result (or in a batch its error) in the output
    bool failed = false;
    bool usage_failed = false;
    bool stdout_failed = false;

    // Formats file i's outcome; called under `mutex`, in input order.
    const auto emit = [&](std::size_t i) {
        Done& d = done[i];
        if (!d.segmentation) {
            const std::string error = with_flags(d.error);
            progress.print_line(failure_line(d.error, d.usage));
            failed = true;
            usage_failed = usage_failed || d.usage;
            if (several && format_ == "json") out += (placed_any ? ",\n" : "[\n") + json_error(files_[i], error);
            if (several && format_ == "csv") out += csv_error_row(files_[i], error, !placed_any);
            placed_any = placed_any || (several && (format_ == "json" || format_ == "csv"));
            return;
        }
        d.segmentation->behaviour_names = names;
        const mocapseg::Segmentation& s = *d.segmentation;
        if (format_ == "json") {
            if (several) out += placed_any ? ",\n" : "[\n";
            out += mocapseg::to_json(s, parameters, files_[i], timing_ ? &d.times : nullptr);
        } else if (format_ == "csv") {
            out += several ? with_input_column(mocapseg::to_csv(s), files_[i], !placed_any) : mocapseg::to_csv(s);
        } else if (format_ == "eaf") {
            out += mocapseg::to_eaf(s, media_);   // no --media: no media link (a motion file is none)
        } else if (format_ == "labels") {
            out += mocapseg::to_labels(s);
        } else {
            out += mocapseg::to_text(s, files_[i]);
        }
        placed_any = true;
        if (!split_folder_.empty()) {
            mocapseg::Segmentation& pieces = segments[i].emplace();
            pieces.segments = s.segments;
            pieces.behaviour_names = s.behaviour_names;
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
        if (stream && !out.empty() && !stdout_failed) {
            progress.clear_line();
            std::cout << out << std::flush;
            stdout_failed = !std::cout;
            out.clear();
        }
    });

    if (shared_behaviours_) {
        std::vector<mocapseg::Segmentation*> batch;
        for (Done& d : done)
            if (d.segmentation) batch.push_back(&*d.segmentation);
        mocapseg::group_behaviours(batch, options_.behaviours);
        while (next_out < files_.size()) emit(next_out++);
    }
    if (!placed_any) return exit_status(failed, usage_failed);    // nothing to show: write no output at all
    if (format_ == "json" && several) out += "]\n";
    try {
        if (stdout_failed) throw mocapseg::Error("<stdout>", "cannot write output");
        // Every output file is staged complete before the first is renamed into place, so that a
        // failure anywhere leaves them all as they were.
        mocapseg::OutputSet outputs;
        if (!split_folder_.empty()) stage_splits(files_, segments, stamps, split_folder_, force_, input_.asf, read, targets, outputs);
        std::string svg;
        if (!report_.empty()) svg = mocapseg::to_svg(*first, report_trace, parameters, files_.front(), report_options_);
        if (!report_.empty() && !report_to_stdout) outputs.add(report_, std::move(svg));
        if (!output_.empty()) outputs.add(output_, out);
        outputs.commit();
        if (output_.empty()) write_output(output_, out);
        if (report_to_stdout) write_output("", svg);
    } catch (const mocapseg::Error& e) {
        std::cerr << "mocapseg-cli: " << with_flags(e.what()) << "\n";
        return exit_failed;
    }
    return exit_status(failed, usage_failed);
}

}  // namespace cli
