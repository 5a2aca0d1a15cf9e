// SPDX-License-Identifier: MIT
#include "batch_memory.hpp"

#include "mocapseg/error.hpp"

#include <chrono>
#include <iostream>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace bench {
namespace {

struct ChildRun {
    double peak_rss_mb = 0.0;
    double seconds = 0.0;
};

// Runs `args` (args[0] the program) with standard output to /dev/null; its own peak RSS.
ChildRun run_measured(const std::vector<std::string>& args) {
    const auto start = std::chrono::steady_clock::now();
    const pid_t pid = fork();
    if (pid < 0) throw mocapseg::Error("cannot fork the batch process");
    if (pid == 0) {
        const int null = open("/dev/null", O_WRONLY);
        if (null >= 0) dup2(null, STDOUT_FILENO);
        std::vector<std::string> copies = args;
        std::vector<char*> argv;
        for (std::string& arg : copies) argv.push_back(arg.data());
        argv.push_back(nullptr);
        execv(argv[0], argv.data());
        _exit(127);
    }
    int status = 0;
    rusage usage{};
    if (wait4(pid, &status, 0, &usage) != pid || !WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw mocapseg::Error(args[0], "the batch run failed (status " + std::to_string(status) + ")");
    ChildRun run;
    run.peak_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;   // KiB on Linux
    run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return run;
}

}  // namespace

nlohmann::json batch_memory(const std::string& cli, const MotionFile& file, const std::vector<int>& file_counts) {
    nlohmann::json rows = nlohmann::json::array();
    double one = 0.0;
    for (const int count : file_counts) {
        std::cerr << "batch memory: " << count << " x " << file.frames << " frames ...\n";
        std::vector<std::string> args{cli, "-j", "2", "--format", "csv", "--asf", file.asf};
        for (int i = 0; i < count; ++i) args.push_back(file.amc);
        const ChildRun run = run_measured(args);
        if (rows.empty()) one = run.peak_rss_mb;
        rows.push_back({{"files", count}, {"peak_rss_mb", run.peak_rss_mb}, {"seconds", run.seconds},
                        {"over_one_file", run.peak_rss_mb / one}});
    }
    return rows;
}

}  // namespace bench
