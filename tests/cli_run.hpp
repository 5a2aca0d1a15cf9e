// SPDX-License-Identifier: MIT
#pragma once
// Runs the built mocapseg-cli (MOCAPSEG_CLI, defined by tests/CMakeLists.txt) for the tests of its
// output options, capturing the exit status, stdout and stderr.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace cli_run {

struct Run {
    int status = -1;
    std::string out;
    std::string err;
};

inline std::string slurp(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// This process's folder for scratch files, removed when the test program exits.
inline const std::filesystem::path& scratch_root() {
    struct Root {
        std::filesystem::path path;
        ~Root() {
            std::error_code ec;
            std::filesystem::remove_all(path, ec);
        }
    };
    static const Root root{std::filesystem::temp_directory_path() / ("mocapseg-outputs-" + std::to_string(::getpid()))};
    return root.path;
}

/// A fresh, empty scratch folder for one test.
inline std::filesystem::path scratch(const std::string& name) {
    const auto dir = scratch_root() / name;
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

/// Single-quotes `text` for the shell.
inline std::string quoted(const std::string& text) {
    std::string out = "'";
    for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/// Runs mocapseg-cli with `args` (already shell-quoted where needed).
inline Run cli(const std::string& args) {
    const auto& dir = scratch_root();
    std::filesystem::create_directories(dir);
    const auto out = dir / "stdout", err = dir / "stderr";
    const std::string command = quoted(MOCAPSEG_CLI) + " " + args + " >" + quoted(out.string()) + " 2>" + quoted(err.string());
    const int raw = std::system(command.c_str());
    Run r;
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
}

}  // namespace cli_run
