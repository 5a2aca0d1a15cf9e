// SPDX-License-Identifier: MIT
#include "stdin_copy.hpp"

#include <mocapseg/error.hpp>

#include <algorithm>
#include <fstream>
#include <iostream>
#include <vector>

namespace cli {

StdinCopy::StdinCopy(const std::string& format) : folder_("mocapseg-stdin-") {
    path_ = (folder_.path() / ("stdin." + format)).string();
    std::ofstream out(path_, std::ios::binary);
    std::vector<char> buffer(1 << 20);
    long line = 1;
    while (std::cin.read(buffer.data(), static_cast<std::streamsize>(buffer.size())) || std::cin.gcount() > 0) {
        const auto end = buffer.begin() + std::cin.gcount();
        // Binary input (cat /dev/zero) would be copied until the disk is full; the readers would
        // refuse it at its first NUL anyway, so the copy does, at once.
        const auto nul = std::find(buffer.begin(), end, '\0');
        line += static_cast<long>(std::count(buffer.begin(), nul, '\n'));
        if (nul != end) throw mocapseg::Error("<stdin>", line, "expected text, found a NUL byte (binary data?)");
        out.write(buffer.data(), std::cin.gcount());
    }
    if (!out || std::cin.bad()) throw mocapseg::Error("<stdin>", "cannot copy it to " + path_);
}

std::string StdinCopy::named(std::string message) const {
    for (std::size_t at; (at = message.find(path_)) != std::string::npos;) message.replace(at, path_.size(), "<stdin>");
    return message;
}

}  // namespace cli
