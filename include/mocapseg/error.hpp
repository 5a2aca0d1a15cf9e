// SPDX-License-Identifier: MIT
#pragma once
// The one exception type of mocapseg. Every failure the library reports -- unreadable or malformed
// input, options that cannot work, a solver that does not converge -- is an mocapseg::Error whose
// what() is a single line "FILE:LINE: message" (or "FILE: message" when no line applies, or just
// "message" when no file is involved), so a command-line tool can print it as it is.
//
// An OptionError is the Error of a setting that cannot work (`--median-window 4`): the caller's
// mistake rather than the input's, which a command-line tool reports as a usage error (exit 2).
//
// Messages name an option by its one name, as `option 'median_window'`: the Options field's key,
// the Python keyword, and with '-' for '_' the command-line flag (which mocapseg-cli prints instead).
#include <stdexcept>
#include <string>

namespace mocapseg {

class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message);
    Error(const std::string& file, const std::string& message);
    Error(const std::string& file, long line, const std::string& message);

    const std::string& file() const noexcept { return file_; }
    long line() const noexcept { return line_; }  // 0 when no line applies
    const std::string& message() const noexcept { return message_; }  // without the location

private:
    std::string file_;
    long line_ = 0;
    std::string message_;
};

/// An option that cannot work, found by validate() before any input is read.
class OptionError : public Error {
public:
    using Error::Error;
};

}  // namespace mocapseg
