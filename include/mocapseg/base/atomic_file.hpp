// SPDX-License-Identifier: MIT
#pragma once
// Output files that no reader ever sees half-written: content goes to a temporary file beside the
// target, which is renamed over it only when complete. And private scratch folders, which, like those
// temporary files, a program stopped by a signal removes on its way out.
//
//   mocapseg::write_file_atomically("86_01.json", json);
//
//   mocapseg::AtomicFile out("piece.amc");      // piece by piece, in bounded memory
//   out.write(header); out.write(frame_block); ...
//   out.commit();
//
//   mocapseg::TemporaryFolder scratch("mocapseg-stdin-");   // private, removed when done
#include <filesystem>
#include <string>
#include <string_view>

namespace mocapseg {

/// Writes `content` to a temporary file beside `path`, then renames it over `path`, so `path` is
/// either absent/unchanged or complete. Throws mocapseg::Error naming `path` on any failure.
void write_file_atomically(const std::string& path, const std::string& content);

/// Deletes the temporary file of every AtomicFile that is neither committed nor destroyed, and every
/// live TemporaryFolder with its contents: for a program told to stop (SIGTERM) that exits without
/// running their destructors. The program must end right after it: from then on every AtomicFile and
/// TemporaryFolder waits, for good, before it creates, renames or removes anything, so that nothing is
/// made or committed while the program ends. Thread-safe and done once (later calls return at once);
/// call it from an ordinary thread that owns no AtomicFile or TemporaryFolder (e.g. one waiting in
/// sigwait), not from a signal handler.
void remove_uncommitted_files() noexcept;

/// write_file_atomically for content produced piece by piece (bounded memory): a temporary file
/// beside `path` that only commit() renames over `path`. Destroying an uncommitted AtomicFile
/// removes the temporary file, so on any failure `path` is absent/unchanged. A `path` that is a
/// symbolic link is written through: the file it leads to is replaced (the temporary file is made
/// in that file's folder) and the link stays, as editors and `install` do.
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
    std::string target_;   // path_ with its symbolic links followed: what commit() replaces
    std::string temp_;
    int fd_ = -1;
    std::string buffer_;
};

/// A private folder in `parent` (default: the system's temporary directory, TMPDIR), named `prefix`
/// + 6 random characters, removed with its contents when destroyed or by remove_uncommitted_files().
/// Throws mocapseg::Error naming the parent if it cannot be made there (std::filesystem's error if
/// TMPDIR names no folder).
class TemporaryFolder {
public:
    explicit TemporaryFolder(const std::string& prefix, const std::filesystem::path& parent = {});
    ~TemporaryFolder();
    TemporaryFolder(const TemporaryFolder&) = delete;
    TemporaryFolder& operator=(const TemporaryFolder&) = delete;

    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

}  // namespace mocapseg
