// SPDX-License-Identifier: MIT
#include "bench_input.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/io/synthetic.hpp"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fcntl.h>
#include <unistd.h>

namespace bench {
namespace fs = std::filesystem;

namespace {

const char* const kCmuTrials[] = {"86_01.amc", "86_09.amc"};

std::string read_text(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw mocapseg::Error(path, "cannot open");
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

void write_text(const std::string& path, const std::string& text) {
    std::ofstream out(path, std::ios::binary);
    out << text;
    if (!out.flush()) throw mocapseg::Error(path, "cannot write");
}

bool starts_with_digit(const std::string& text, std::size_t at) { return at < text.size() && text[at] >= '0' && text[at] <= '9'; }

/// Splits an AMC text into its header (everything before the first frame number) and each frame's
/// bone lines (everything between two frame-number lines), line endings kept.
void split_frames(const std::string& text, std::string* header, std::vector<std::string>& bodies) {
    std::size_t line = 0;
    std::size_t body_start = std::string::npos;
    while (line < text.size()) {
        std::size_t next = text.find('\n', line);
        next = next == std::string::npos ? text.size() : next + 1;
        if (starts_with_digit(text, line)) {
            if (body_start == std::string::npos) {
                if (header) *header = text.substr(0, line);
            } else {
                bodies.push_back(text.substr(body_start, line - body_start));
            }
            body_start = next;
        }
        line = next;
    }
    if (body_start == std::string::npos) return;
    bodies.push_back(text.substr(body_start));
    if (bodies.back().empty() || bodies.back().back() != '\n') bodies.back() += '\n';  // the next frame follows it
}

bool has_cmu_data(const std::string& dir) {
    if (dir.empty()) return false;
    std::error_code ec;
    for (const char* trial : kCmuTrials)
        if (!fs::is_regular_file(fs::path(dir) / trial, ec)) return false;
    return fs::is_regular_file(fs::path(dir) / "86.asf", ec);
}

std::uintmax_t synthetic_bytes_per_frame() {
    mocapseg::SyntheticOptions options;
    options.frames = 1200;
    std::ostringstream amc;
    mocapseg::write_synthetic_amc(amc, options);
    return amc.str().size() / static_cast<std::uintmax_t>(options.frames) + 1;
}

}  // namespace

MotionWriter::MotionWriter(const std::string& cmu_dir, const mocapseg::TemporaryFolder& dir) : dir_(dir) {
    asf_ = (dir.path() / "skeleton.asf").string();
    if (!has_cmu_data(cmu_dir)) {
        write_text(asf_, mocapseg::synthetic_asf());
        return;
    }
    fs::copy_file(fs::path(cmu_dir) / "86.asf", asf_);
    bool first = true;
    for (const char* trial : kCmuTrials) {
        split_frames(read_text((fs::path(cmu_dir) / trial).string()), first ? &header_ : nullptr, bodies_);
        first = false;
    }
    for (const std::string& body : bodies_) body_bytes_ += body.size();
}

std::string MotionWriter::description() const {
    return real() ? "CMU 86_01 + 86_09, cycled" : "synthetic (write_synthetic_amc, seed 1)";
}

std::uintmax_t MotionWriter::estimated_bytes(long frames) const {
    static const std::uintmax_t synthetic = synthetic_bytes_per_frame();
    const std::uintmax_t per_frame = real() ? body_bytes_ / bodies_.size() + 8 : synthetic;
    return per_frame * static_cast<std::uintmax_t>(frames) + header_.size();
}

MotionFile MotionWriter::write(const std::string& name, long frames) const {
    MotionFile file;
    file.amc = (dir_.path() / (name + ".amc")).string();
    file.asf = asf_;
    file.frames = frames;
    {
        std::ofstream out(file.amc, std::ios::binary);
        if (real()) {
            // Frame-number lines get the line ending of the frames' own lines (CRLF in the CMU files).
            const std::string ending = bodies_.front().find("\r\n") != std::string::npos ? "\r\n" : "\n";
            out << header_;
            for (long f = 0; f < frames; ++f)
                out << f + 1 << ending << bodies_[static_cast<std::size_t>(f) % bodies_.size()];
        } else {
            mocapseg::SyntheticOptions options;
            options.frames = frames;
            mocapseg::write_synthetic_amc(out, options);
        }
        if (!out.flush()) throw mocapseg::Error(file.amc, "cannot write (disk full?)");
    }
    // Written back now rather than by the kernel while the file is being timed.
    const int descriptor = open(file.amc.c_str(), O_RDONLY);
    if (descriptor >= 0) {
        fsync(descriptor);
        close(descriptor);
    }
    file.bytes = fs::file_size(file.amc);
    return file;
}

mocapseg::InputOptions input_for(const MotionFile& file) {
    mocapseg::InputOptions input;
    input.asf = file.asf;
    return input;
}


}  // namespace bench
