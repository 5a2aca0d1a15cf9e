// SPDX-License-Identifier: MIT
#include "measure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <fstream>

#include <sys/resource.h>

namespace bench {

using json = nlohmann::json;

double ms_since(Clock::time_point start) {
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

double thread_cpu_ms() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

double median_of(std::vector<double> samples) {
    std::sort(samples.begin(), samples.end());
    const std::size_t n = samples.size();
    return n % 2 == 1 ? samples[n / 2] : 0.5 * (samples[n / 2 - 1] + samples[n / 2]);
}

void Stopwatch::start() {
    wall_start_ = Clock::now();
    cpu_start_ = thread_cpu_ms();
}

void Stopwatch::stop() {
    wall_.push_back(ms_since(wall_start_));
    cpu_.push_back(thread_cpu_ms() - cpu_start_);
}

Stats wall_stats(const std::vector<double>& wall_ms) {
    Stats s;
    s.runs = static_cast<int>(wall_ms.size());
    s.min = *std::min_element(wall_ms.begin(), wall_ms.end());
    s.max = *std::max_element(wall_ms.begin(), wall_ms.end());
    s.median = median_of(wall_ms);
    s.cpu_median = std::nan("");
    return s;
}

Stats Stopwatch::stats() const {
    Stats s = wall_stats(wall_);
    s.cpu_median = median_of(cpu_);
    return s;
}

json to_json(const Stats& s) {
    return {{"median_ms", s.median}, {"min_ms", s.min}, {"max_ms", s.max}, {"cpu_median_ms", s.cpu_median}, {"runs", s.runs}};
}

long status_field(const std::string& name) {
    std::ifstream status("/proc/self/status");
    std::string line;
    while (std::getline(status, line))
        if (line.rfind(name, 0) == 0) return std::atol(line.c_str() + name.size());
    return -1;
}

int thread_count() { return static_cast<int>(status_field("Threads:")); }

double ru_maxrss_mb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

double peak_rss_mb() {
    const long kib = status_field("VmHWM:");
    return kib >= 0 ? static_cast<double>(kib) / 1024.0 : ru_maxrss_mb();
}

double load_average() {
    double load = 0.0;
    return getloadavg(&load, 1) == 1 ? load : -1.0;
}

json to_json(const mocapseg::StageTimes& t) {
    json j;
    for (const mocapseg::Stage stage : mocapseg::all_stages)
        if (t.ran(stage)) j[mocapseg::stage_key(stage)] = t[stage];
    j["total"] = t.total();
    return j;
}

}  // namespace bench
