// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"

#include "detail/text_scan.hpp"

namespace mocapseg {
namespace {
// A file name may hold a line break or a terminal escape (shown as \xNN, the message stays one line)
// or be 4,096 bytes long (shown shortened, the message stays short).
std::string located(const std::string& file, long line, const std::string& message) {
    if (file.empty()) return message;
    const std::string name = text::shown_path(file);
    if (line <= 0) return name + ": " + message;
    return name + ":" + std::to_string(line) + ": " + message;
}
}  // namespace

Error::Error(const std::string& message) : Error(std::string(), 0, message) {}

Error::Error(const std::string& file, const std::string& message) : Error(file, 0, message) {}

Error::Error(const std::string& file, long line, const std::string& message)
    : std::runtime_error(located(file, line, message)), file_(file), line_(line), message_(message) {}

}  // namespace mocapseg
