// SPDX-License-Identifier: MIT
// What several commands do alike: write an output, list the files a run reads, run files in
// parallel and give their memory back between them.
#include "commands.hpp"

#include <mocapseg/base/atomic_file.hpp>
#include <mocapseg/error.hpp>
#include <mocapseg/io/motion_format.hpp>

#include <algorithm>
#include <atomic>
#include <iostream>
#include <thread>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace cli {

void write_output(const std::string& path, const std::string& content) {
    if (!path.empty()) return mocapseg::write_file_atomically(path, content);
    std::cout << content << std::flush;
    if (!std::cout) throw mocapseg::Error("<stdout>", "cannot write output");
}

int exit_status(bool failed, bool usage_failed) { return usage_failed ? exit_usage : failed ? exit_failed : exit_ok; }

std::string failure_line(const std::string& message, bool usage) {
    return "mocapseg-cli: " + with_flags(message) + (usage ? " (run with --help for usage)" : "");
}

void release_freed_memory() {
#ifdef __GLIBC__
    malloc_trim(0);
#endif
}

void parallel_for(std::size_t count, int jobs, const std::function<void(std::size_t)>& task) {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const std::size_t threads = std::min<std::size_t>(count, jobs > 0 ? static_cast<std::size_t>(jobs) : cores);
    std::atomic<std::size_t> next{0};
    auto worker = [&] {
        for (std::size_t i = next++; i < count; i = next++) task(i);
    };
    std::vector<std::thread> pool;
    for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(worker);
    worker();
    for (std::thread& t : pool) t.join();
}

// Every file the run reads: the inputs, their skeletons, the joint map and the truth files.
std::vector<std::string> files_read(const std::vector<std::string>& files, const mocapseg::InputOptions& input,
                                    const std::vector<std::string>& truth_files) {
    std::vector<std::string> read = files;
    if (!input.asf.empty()) read.push_back(input.asf);
    if (!input.joint_map.empty()) read.push_back(input.joint_map);
    read.insert(read.end(), truth_files.begin(), truth_files.end());
    if (input.asf.empty())
        for (const std::string& file : files) {
            try {
                if (mocapseg::motion_format(file) == mocapseg::MotionFormat::amc) read.push_back(mocapseg::find_skeleton(file));
            } catch (const mocapseg::Error&) {  // reading the input will say so
            }
        }
    return read;
}

}  // namespace cli
