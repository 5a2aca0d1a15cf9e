// SPDX-License-Identifier: MIT
#pragma once
// The subcommands of mocapseg-cli. Each registers its options on the CLI11 app and runs after parsing.
#include <mocapseg/outputs/report.hpp>
#include <mocapseg/pipeline/options.hpp>
#include <mocapseg/features/motion_source.hpp>

#include "progress.hpp"

#include <CLI/CLI.hpp>

#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace cli {

constexpr int exit_ok = 0;
constexpr int exit_failed = 1;
constexpr int exit_usage = 2;

/// A usage mistake found after parsing (e.g. two options that exclude each other): exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

/// The default command: segment every input file (in parallel) and print one result per file.
class SegmentCommand {
public:
    void add_to(CLI::App& app);
    int run();

private:
    struct Plan;
    /// Every usage mistake, and the method the flags select, before anything is read: throws
    /// UsageError or mocapseg::OptionError (exit 2).
    void check_usage();
    /// The outputs checked against the inputs, each other and their folders; the truth and names read.
    Plan plan_outputs();

    CLI::App* app_ = nullptr;
    mocapseg::Options options_;
    mocapseg::InputOptions input_;
    std::vector<std::string> files_;
    std::string format_ = "json";
    std::string output_;
    bool timing_ = false;
    int jobs_ = 0;
    std::string report_;                    // --report: SVG of the one input file
    mocapseg::ReportOptions report_options_;
    std::vector<std::string> truth_files_;  // --truth: drawn in the report
    std::string split_folder_;              // --split: one motion file per segment
    bool force_ = false;                    // --force: --split may replace existing files
    std::string media_;                     // --media: the file an EAF links to (default: none)
    std::string input_format_;              // --input-format: of standard input (-)
    bool shared_behaviours_ = false;        // --shared-behaviours: one behaviour space for all inputs
    std::string behaviour_names_;           // --behaviour-names: FILE naming behaviour ids
    ProgressMode progress_ = ProgressMode::automatic;   // --progress, --no-progress
};

/// A subcommand of mocapseg-cli: selected when the command line names it.
class Subcommand {
public:
    bool selected() const { return command_ != nullptr && command_->parsed(); }

protected:
    CLI::App* command_ = nullptr;   // set by add_to
};

/// `mocapseg-cli eval`: accuracy of predicted cuts against human ground truth.
class EvalCommand : public Subcommand {
public:
    void add_to(CLI::App& app);
    int run();

private:
    mocapseg::Options options_;
    mocapseg::InputOptions input_;
    std::vector<std::string> truth_files_;
    std::vector<std::string> predictions_;
    double tolerance_s_ = 0.5;
    long frames_ = 0;                        // --frames: of results that give none
    std::string format_ = "table";
    std::string output_;
    int jobs_ = 0;
};

/// `mocapseg-cli convert --to bvh`: a motion file as BVH.
class ConvertCommand : public Subcommand {
public:
    void add_to(CLI::App& app);
    int run();

private:
    std::string to_;
    mocapseg::InputOptions input_;
    std::string input_file_;
    std::string output_;
};

/// Registers the segmentation options shared by the commands that run the pipeline.
void add_pipeline_options(CLI::App& app, mocapseg::Options& options, mocapseg::InputOptions& input);

/// After parsing `app` (which add_pipeline_options set up): an option that only one method uses
/// selects that method when no --method is given; throws mocapseg::OptionError (exit 2) for an
/// option of the method not chosen, or options of both methods.
void choose_method(const CLI::App& app, mocapseg::Options& options);

/// Exit code of a run whose files were each done or failed: a usage error (mocapseg::OptionError,
/// e.g. --animation naming no animation of a scene, --asf for a BVH file) in any file's failure
/// makes it 2, as it would be before any file is read; another failure 1.
int exit_status(bool failed, bool usage_failed);

/// The one line mocapseg-cli prints for a file's failure: a usage error says where usage is told.
std::string failure_line(const std::string& message, bool usage);

/// Writes `content` atomically to `path`, or to stdout when `path` is empty; throws mocapseg::Error.
void write_output(const std::string& path, const std::string& content);

/// `message` with the library's names of options (`option 'median_window'`) as this tool's flags
/// (`--median-window`): one name everywhere, spelt as each interface spells it.
std::string with_flags(const std::string& message);

/// Every file a run reads (the inputs, their ASF skeletons, the joint map, the truth files), which
/// no output may replace.
std::vector<std::string> files_read(const std::vector<std::string>& files, const mocapseg::InputOptions& input,
                                    const std::vector<std::string>& truth_files);

/// Gives the pages of memory freed so far back to the system (glibc's malloc_trim), called by a
/// worker between files: otherwise what one worker frees stays in its heap, fragmented, where the
/// other worker's next file cannot use it, and a batch's peak grows with its number of files.
void release_freed_memory();

/// Runs `task(i)` for i in [0, count) on up to `jobs` threads (0: all cores), taking i in order.
void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& task);

}  // namespace cli
