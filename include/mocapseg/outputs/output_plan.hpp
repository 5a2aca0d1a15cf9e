// SPDX-License-Identifier: MIT
#pragma once
// The files one run writes, checked against the files it reads before anything is read, and
// written together: a run either replaces all its outputs with complete files or leaves every one
// as it was.
//
//   mocapseg::check_outputs({"86_01.amc", "86.asf"}, {"cuts.json", "report.svg"});  // throws before work
//   mocapseg::OutputSet outputs;
//   outputs.add("cuts.json", json);
//   outputs.add("report.svg", svg);
//   outputs.commit();   // every file staged and synced first, then all renamed into place
#include "mocapseg/base/atomic_file.hpp"

#include <string>
#include <vector>

namespace mocapseg {

/// Whether `a` and `b` name the same file: the same device and inode when both exist (links and
/// symlinks included), the same absolute path with symlinks resolved when neither does.
bool same_file(const std::string& a, const std::string& b);

/// Throws mocapseg::Error naming the first output that cannot be written as planned: one that is a
/// directory, that resolves to one of `inputs` (it would replace the data it is made from) or to an
/// earlier output, or whose folder is missing or not writable. Devices and pipes (/dev/stdout) are
/// written through and only checked against inputs.
void check_outputs(const std::vector<std::string>& inputs, const std::vector<std::string>& outputs);

/// Throws mocapseg::Error unless `directory` is a writable folder or can be created (its nearest
/// existing ancestor is one).
void check_output_directory(const std::string& directory);

/// The identity of a file as read: where it lives, its size and its last change. A file that is
/// read twice must have the same stamp both times, or the second read is not of validated data.
struct FileStamp {
    unsigned long long device = 0, inode = 0;
    long long size = 0, modified_ns = 0;
    bool regular = false;
    friend bool operator==(const FileStamp& a, const FileStamp& b) {
        return a.device == b.device && a.inode == b.inode && a.size == b.size && a.modified_ns == b.modified_ns;
    }
};

/// The stamp of `path` (following symlinks); throws mocapseg::Error when it cannot be had.
FileStamp stamp_of(const std::string& path);

/// Every output file of a run, staged as temporary files beside their targets and committed together.
class OutputSet {
public:
    /// Stages `content` for `path` (a device or pipe is written through at commit()).
    void add(const std::string& path, const std::string& content);
    /// Takes a file written piece by piece (e.g. a --split piece); it is closed at once.
    void add(AtomicFile file);
    /// Renames every staged file into place, then writes the devices. If a rename fails, the files
    /// already renamed that did not exist before are removed again, and the error is thrown.
    void commit();

private:
    std::vector<AtomicFile> files_;
    std::vector<std::pair<std::string, std::string>> devices_;   // path, content
};

}  // namespace mocapseg
