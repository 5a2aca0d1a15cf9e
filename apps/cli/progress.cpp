// SPDX-License-Identifier: MIT
#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

namespace cli {
namespace {

constexpr long long_file_frames = 7200;                      // a minute at 120 fps
constexpr auto terminal_interval = std::chrono::milliseconds(250);
constexpr auto plain_interval = std::chrono::seconds(5);

// 1234567 -> "1,234,567"
std::string grouped(long long value) {
    std::string digits = std::to_string(std::max(0LL, value));
    for (int at = static_cast<int>(digits.size()) - 3; at > 0; at -= 3) digits.insert(static_cast<std::size_t>(at), ",");
    return digits;
}

std::string clock_text(double seconds) {
    const long total = std::lround(seconds);
    char text[32];
    if (total >= 3600) std::snprintf(text, sizeof text, "%ld:%02ld:%02ld", total / 3600, total / 60 % 60, total % 60);
    else std::snprintf(text, sizeof text, "%ld:%02ld", total / 60, total % 60);
    return text;
}

}  // namespace

void add_progress_flags(CLI::App& app, ProgressMode& mode) {
    CLI::Option* on = app.add_flag_callback("--progress", [&mode] { mode = ProgressMode::always; },
                                            "show progress on stderr (files, frames/s, time left), as plain lines when "
                                            "stderr is no terminal (default: on a terminal, for several files or over a "
                                            "minute of motion)");
    CLI::Option* off = app.add_flag_callback("--no-progress", [&mode] { mode = ProgressMode::never; }, "never show progress");
    on->excludes(off);
}

std::vector<std::uintmax_t> input_sizes(const std::vector<std::string>& paths) {
    std::vector<std::uintmax_t> sizes;
    for (const std::string& path : paths) {
        std::error_code unknown;   // e.g. a pipe, or a file that is not there (reading it will say)
        const std::uintmax_t size = std::filesystem::file_size(path, unknown);
        sizes.push_back(unknown ? 0 : size);
    }
    return sizes;
}

bool stderr_is_terminal() { return isatty(STDERR_FILENO) == 1; }

class Progress::Watch : public mocapseg::Observer {
public:
    Watch(Progress& progress, std::size_t file, mocapseg::Observer* inner) : progress_(progress), file_(file), inner_(inner) {}

    void on_input(long frames, std::uintmax_t bytes_read, std::uintmax_t input_bytes) override {
        {
            const std::lock_guard<std::mutex> lock(progress_.mutex_);
            File& f = progress_.files_[file_];
            f.frames = frames;
            f.bytes_read = bytes_read;
            if (input_bytes > 0) f.bytes = input_bytes;
        }
        if (inner_) inner_->on_input(frames, bytes_read, input_bytes);
    }
    void on_band(const mocapseg::SimilarityBand& band, int clip_length) override {
        if (inner_) inner_->on_band(band, clip_length);
    }
    void on_labels(mocapseg::LabelStage stage, const std::vector<int>& labels) override {
        if (inner_) inner_->on_labels(stage, labels);
    }
    void on_stage_time(mocapseg::Stage stage, double ms) override {
        if (inner_) inner_->on_stage_time(stage, ms);
    }

private:
    Progress& progress_;
    std::size_t file_;
    mocapseg::Observer* inner_;
};

Progress::Progress(ProgressMode mode, std::vector<std::uintmax_t> input_bytes, bool terminal)
    : mode_(mode), terminal_(terminal), files_(input_bytes.size()), watches_(input_bytes.size()) {
    for (std::size_t i = 0; i < files_.size(); ++i) files_[i].bytes = input_bytes[i];
    if (mode_ == ProgressMode::always || (mode_ == ProgressMode::automatic && terminal_)) thread_ = std::thread([this] { run(); });
}

Progress::~Progress() {
    if (!thread_.joinable()) return;
    {
        const std::lock_guard<std::mutex> lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    thread_.join();
}

mocapseg::Observer* Progress::watch(std::size_t file, mocapseg::Observer* inner) {
    if (!thread_.joinable()) return inner;   // nobody watches: no counting
    const std::lock_guard<std::mutex> lock(mutex_);
    watches_[file] = std::make_unique<Watch>(*this, file, inner);
    return watches_[file].get();
}

void Progress::done(std::size_t file) {
    if (!thread_.joinable()) return;
    const std::lock_guard<std::mutex> lock(mutex_);
    files_[file].done = true;
    files_[file].bytes_read = files_[file].bytes;
    if (!terminal_ && visible()) draw(false);   // a plain line for every file finished
}

void Progress::print_line(const std::string& line) {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_) std::cerr << "\r\033[K";
    drawn_ = false;
    std::cerr << line << '\n' << std::flush;
}

void Progress::clear_line() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (drawn_) std::cerr << "\r\033[K" << std::flush;
    drawn_ = false;
}

std::string Progress::status(std::size_t files_done, std::size_t files, long frames, double seconds, double fraction) {
    std::string text = std::to_string(files_done) + "/" + std::to_string(files) + " files, " + grouped(frames) + " frames";
    if (seconds > 0.0) text += ", " + grouped(std::llround(static_cast<double>(frames) / seconds)) + " frames/s";
    if (files_done < files) {
        // Time left from how much of the inputs is read, once enough is to say.
        if (fraction > 0.01 && seconds >= 0.5) text += ", " + clock_text(seconds * (1.0 - fraction) / fraction) + " left";
    } else {
        text += ", " + clock_text(seconds);
    }
    return text;
}

bool Progress::visible() const {
    if (mode_ == ProgressMode::always) return true;
    if (files_.size() > 1) return true;
    return std::any_of(files_.begin(), files_.end(), [](const File& f) { return f.frames >= long_file_frames; });
}

void Progress::draw(bool final) {
    std::size_t files_done = 0;
    long frames = 0;
    std::uintmax_t bytes = 0, bytes_read = 0;
    for (const File& f : files_) {
        files_done += f.done ? 1 : 0;
        frames += f.frames;
        bytes += f.bytes;
        bytes_read += std::min(f.bytes_read, f.bytes);
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double fraction = bytes > 0 ? static_cast<double>(bytes_read) / static_cast<double>(bytes) : 0.0;
    const std::string line = status(files_done, files_.size(), frames, seconds, fraction);
    if (terminal_) {
        std::cerr << "\r\033[K" << (final ? "" : "mocapseg-cli: " + line) << std::flush;
        drawn_ = !final;
    } else {
        std::cerr << "mocapseg-cli: " << line << '\n' << std::flush;
        last_plain_ = std::chrono::steady_clock::now();
    }
}

void Progress::run() {
    std::unique_lock<std::mutex> lock(mutex_);
    while (!stop_) {
        // Plain lines come as files end (done()) and every few seconds between.
        if (visible() && (terminal_ || std::chrono::steady_clock::now() - last_plain_ >= plain_interval)) draw(false);
        wake_.wait_for(lock, terminal_ ? terminal_interval : std::chrono::duration_cast<std::chrono::milliseconds>(plain_interval));
    }
    if (terminal_ && drawn_) draw(true);   // leave the terminal as it was
}

}  // namespace cli
