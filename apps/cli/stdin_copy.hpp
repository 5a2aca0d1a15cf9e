// SPDX-License-Identifier: MIT
#pragma once
// Standard input ("-") copied to stdin.amc or stdin.bvh in a private temporary folder: the readers
// stream files, and reading stops at the first error either way. Removed when the command ends or a
// signal ends it.
//
//   cli::StdinCopy copy("bvh");
//   segment_file(copy.path(), ...);          // errors name the copy ...
//   std::cerr << copy.named(error);          // ... and are shown naming <stdin>
#include <mocapseg/base/atomic_file.hpp>

#include <string>

namespace cli {

class StdinCopy {
public:
    /// Copies all of standard input; throws mocapseg::Error at a NUL byte (binary input) or if the
    /// copy cannot be written.
    explicit StdinCopy(const std::string& format);

    const std::string& path() const { return path_; }
    /// `message` naming standard input where it names the copy.
    std::string named(std::string message) const;

private:
    mocapseg::TemporaryFolder folder_;   // removed with the copy, also when a signal ends the run
    std::string path_;
};

}  // namespace cli
