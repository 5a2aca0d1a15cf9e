// SPDX-License-Identifier: MIT
#pragma once
// Progress of mocapseg-cli on stderr, never stdout: files done / total, frames read, frames per
// second and time left, from how much of the inputs is read.
//
//   cli::Progress progress(cli::ProgressMode::automatic, file_sizes, jobs);
//   mocapseg::Observer* watch = progress.watch(i, inner_observer);   // per file, on its thread
//   ... segment file i with `watch` ...; progress.done(i);
//   progress.print_line("mocapseg-cli: take.amc: ...");   // other stderr lines, kept apart from it
//
// On a terminal one status line is redrawn in place (and cleared at the end); elsewhere, when asked
// for with --progress, plain lines ("3/4 files, ...") as each file ends and every few seconds.
// Automatic mode shows it on a terminal for long work only: several files, or a file over a minute
// of motion (7,200 frames at the CMU rate, 120 fps).
#include <mocapseg/pipeline/observer.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace cli {

enum class ProgressMode { automatic, always, never };

/// --progress (always, as plain lines when stderr is no terminal) and --no-progress (never).
void add_progress_flags(CLI::App& app, ProgressMode& mode);
/// Each file's size in bytes, 0 where it is unknown.
std::vector<std::uintmax_t> input_sizes(const std::vector<std::string>& paths);
bool stderr_is_terminal();

class Progress {
public:
    /// `input_bytes`: each file's size (0 if unknown); `terminal`: whether stderr is one.
    Progress(ProgressMode mode, std::vector<std::uintmax_t> input_bytes, bool terminal);
    ~Progress();
    Progress(const Progress&) = delete;
    Progress& operator=(const Progress&) = delete;

    /// An observer for file `file` that counts its reading and passes everything on to `inner`
    /// (may be null). Valid until the Progress ends.
    mocapseg::Observer* watch(std::size_t file, mocapseg::Observer* inner);
    /// File `file` is finished (segmented or failed).
    void done(std::size_t file);
    /// Writes `line` and a newline to stderr without mixing it into the status line.
    void print_line(const std::string& line);
    /// Takes the status line off the terminal, before stdout is written there (it comes back).
    void clear_line();

    /// "3/4 files, 120,000 frames, 45,000 frames/s, 0:02 left" for the state given.
    static std::string status(std::size_t files_done, std::size_t files, long frames, double seconds, double fraction);

private:
    class Watch;
    struct File {
        std::uintmax_t bytes = 0, bytes_read = 0;
        long frames = 0;
        bool done = false;
    };
    void run();
    void draw(bool final);          // under mutex_
    bool visible() const;           // under mutex_

    ProgressMode mode_;
    bool terminal_;
    std::vector<File> files_;
    std::vector<std::unique_ptr<Watch>> watches_;
    std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
    std::chrono::steady_clock::time_point last_plain_ = start_;
    bool drawn_ = false;            // a status line is on the terminal now
    bool stop_ = false;
    std::mutex mutex_;
    std::condition_variable wake_;
    std::thread thread_;
};

}  // namespace cli
