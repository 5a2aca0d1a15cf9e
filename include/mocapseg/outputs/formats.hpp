#pragma once
// Results as text for people and tools: JSON (the CLI's default), CSV, a plain-text table, ELAN
// (EAF) and Audacity label tracks, and atomic file writers so that no reader ever sees a partial
// output file.
//
//   mocapseg::Result r = mocapseg::segment_file("86_01.amc", options);
//   mocapseg::write_file_atomically("86_01.json", mocapseg::to_json(r, options, "86_01.amc"));
#include "mocapseg/pipeline/segmenter.hpp"

#include <string>
#include <string_view>

namespace mocapseg {

/// The JSON document described in the README ("Output format"): input, frames, fps, clips,
/// parameters, cuts, segments, and with `timing` the per-stage milliseconds. Pretty-printed.
std::string to_json(const Result& result, const Options& options, const std::string& input, bool timing = false);

/// One CSV row per segment: start_frame,end_frame,start_s,end_s,label (with a header line).
std::string to_csv(const Result& result);

/// A short readable summary: one line per segment.
std::string to_text(const Result& result, const std::string& input);

/// An ELAN annotation document (EAF 3.0): one tier "mocapseg" with one annotation "label N" per
/// segment, times in milliseconds, linked to `media` (the motion file, or a video recorded with it).
/// `date` is the document's ISO 8601 DATE; empty: the current UTC time.
std::string to_eaf(const Result& result, const std::string& media, const std::string& date = "");

/// An Audacity label track: one line "start_s<TAB>end_s<TAB>label N" per segment, 6 decimals.
std::string to_labels(const Result& result);

/// Writes `content` to a temporary file beside `path`, then renames it over `path`, so `path` is
/// either absent/unchanged or complete. Throws mocapseg::Error naming `path` on any failure.
void write_file_atomically(const std::string& path, const std::string& content);

/// Deletes the temporary file of every AtomicFile that is neither committed nor destroyed: for a
/// program told to stop (SIGTERM) that exits without running their destructors. Thread-safe; call
/// it from an ordinary thread (e.g. one waiting in sigwait), not from a signal handler.
void remove_uncommitted_files() noexcept;

/// write_file_atomically for content produced piece by piece (bounded memory): a temporary file
/// beside `path` that only commit() renames over `path`. Destroying an uncommitted AtomicFile
/// removes the temporary file, so on any failure `path` is absent/unchanged.
///
///   mocapseg::AtomicFile out("piece.amc");
///   out.write(header); out.write(frame_block); ...
///   out.commit();
class AtomicFile {
public:
    /// Creates the temporary file; throws mocapseg::Error naming `path`.
    explicit AtomicFile(const std::string& path);
    ~AtomicFile();
    AtomicFile(AtomicFile&& other) noexcept;
    AtomicFile& operator=(AtomicFile&& other) noexcept;
    AtomicFile(const AtomicFile&) = delete;
    AtomicFile& operator=(const AtomicFile&) = delete;

    void write(std::string_view data);
    /// Flushes, syncs and closes the temporary file (idempotent); the file stays invisible at `path`.
    void close();
    /// close(), then renames the temporary file over `path`.
    void commit();
    const std::string& path() const { return path_; }

private:
    void flush();
    void discard() noexcept;

    std::string path_;
    std::string temp_;
    int fd_ = -1;
    std::string buffer_;
};

}  // namespace mocapseg
