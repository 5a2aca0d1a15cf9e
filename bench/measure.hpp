// SPDX-License-Identifier: MIT
#pragma once
// What the benchmark measures with: wall and thread CPU time of repeated runs (median, min, max), and
// this process's threads and resident memory (from /proc/self/status).
//
//   bench::Stopwatch watch;
//   for (int r = 0; r < 10; ++r) { watch.start(); work(); watch.stop(); }
//   const bench::Stats s = watch.stats();   // s.median, s.min, s.max (ms), s.cpu_median
#include "mocapseg/result.hpp"

#include <nlohmann/json.hpp>

#include <chrono>
#include <string>
#include <vector>

namespace bench {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point start);
/// CPU time of this thread in milliseconds: unlike wall time, hardly inflated when other processes
/// compete for the cores.
double thread_cpu_ms();
double median_of(std::vector<double> samples);

struct Stats {
    double median = 0, min = 0, max = 0;   // wall time
    double cpu_median = 0;                 // thread CPU time
    int runs = 0;
};

/// The wall-time statistics of `wall_ms` (not empty); cpu_median NaN (no CPU time measured).
Stats wall_stats(const std::vector<double>& wall_ms);

/// Times one call at a time: start() before it, stop() after it.
class Stopwatch {
public:
    void start();
    void stop();
    Stats stats() const;

private:
    Clock::time_point wall_start_;
    double cpu_start_ = 0.0;
    std::vector<double> wall_;
    std::vector<double> cpu_;
};

nlohmann::json to_json(const Stats& s);
/// Each stage's time and their total.
nlohmann::json to_json(const mocapseg::StageTimes& t);

/// A number field of /proc/self/status ("Threads:", "VmHWM:" in KiB, ...); -1 if unreadable.
long status_field(const std::string& name);
int thread_count();
/// getrusage's peak resident memory. On Linux ru_maxrss survives execve, so in a child it is at least
/// what the parent had resident when it forked; the child's own peak is VmHWM.
double ru_maxrss_mb();
/// Peak resident memory of this process image (VmHWM), else ru_maxrss.
double peak_rss_mb();
double load_average();

}  // namespace bench
