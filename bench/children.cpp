// SPDX-License-Identifier: MIT
#include "children.hpp"

#include "bench_input.hpp"
#include "measure.hpp"
#include "shared_behaviours.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/pipeline/observer.hpp"
#include "mocapseg/pipeline/segmenter.hpp"

#include <set>

#include <sys/wait.h>
#include <unistd.h>

namespace bench {

using json = nlohmann::json;

namespace {

/// Options that cut a recording into as many segments as its clips allow: the shortest segment, the
/// penalty and the score floor at their least, and the cycle and transition merges off.
mocapseg::Options many_segments_options() {
    mocapseg::Options options;
    options.cycles.longest = 0.0;
    options.transitions.longest = 0.0;
    options.change_points.min_segment = 1e-9;
    options.change_points.penalty = 1e-9;
    options.score.floor = 0.0;
    return options;
}

}  // namespace

json run_child_job(const std::string& amc, const std::string& asf, int runs) {
    MotionFile file;
    file.amc = amc;
    file.asf = asf;
    Stopwatch watch;
    mocapseg::Segmentation result;
    mocapseg::Trace trace(/*keep_band=*/false);
    double first_run_peak_mb = 0.0;
    for (int r = 0; r < runs; ++r) {
        watch.start();
        result = mocapseg::segment_file(file.amc, mocapseg::Options{}, input_for(file), &trace);
        watch.stop();
        if (r == 0) first_run_peak_mb = peak_rss_mb();
    }
    // Later runs can only add the allocator's fragmentation to the peak of one job.
    return {{"frames", result.frames},
            {"clips", result.clips},
            {"cuts", result.cuts.size()},
            {"wall", to_json(watch.stats())},
            {"peak_rss_mb", first_run_peak_mb},
            {"peak_rss_all_runs_mb", peak_rss_mb()},
            {"ru_maxrss_mb", ru_maxrss_mb()},
            {"threads", thread_count()},
            {"stage_times_ms", to_json(trace.times)}};
}

json run_archive_child(int recordings) {
    const std::vector<SegmentSummaries> archive = synthetic_archive(recordings);
    const double input_mb = static_cast<double>(status_field("VmRSS:")) / 1024.0;
    json row = time_archive_grouping(archive);
    row["input_rss_mb"] = input_mb;
    row["peak_rss_mb"] = peak_rss_mb();
    return row;
}

json run_many_segments_child(const std::string& amc, const std::string& asf) {
    MotionFile file;
    file.amc = amc;
    file.asf = asf;
    mocapseg::Trace trace(/*keep_band=*/false);
    const mocapseg::Segmentation result = mocapseg::segment_file(file.amc, many_segments_options(), input_for(file), &trace);
    std::set<int> behaviours;
    for (const mocapseg::Segment& segment : result.segments) behaviours.insert(segment.behaviour);
    return {{"frames", result.frames}, {"segments", result.segments.size()}, {"behaviours", behaviours.size()},
            {"behaviours_ms", trace.times[mocapseg::Stage::behaviours]}, {"total_ms", trace.times.total()},
            {"peak_rss_mb", peak_rss_mb()}};
}

std::string run_self(const std::vector<std::string>& args) {
    int pipe_ends[2];
    if (pipe(pipe_ends) != 0) throw mocapseg::Error("cannot create a pipe to the child process");
    const pid_t pid = fork();
    if (pid < 0) throw mocapseg::Error("cannot fork the child process");
    if (pid == 0) {
        dup2(pipe_ends[1], STDOUT_FILENO);
        close(pipe_ends[0]);
        close(pipe_ends[1]);
        std::vector<char*> argv;
        std::string self = "/proc/self/exe";
        argv.push_back(self.data());
        std::vector<std::string> copies = args;
        for (std::string& arg : copies) argv.push_back(arg.data());
        argv.push_back(nullptr);
        execv(self.c_str(), argv.data());
        _exit(127);
    }
    close(pipe_ends[1]);
    std::string output;
    char buffer[4096];
    for (ssize_t n; (n = read(pipe_ends[0], buffer, sizeof buffer)) > 0;) output.append(buffer, static_cast<std::size_t>(n));
    close(pipe_ends[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw mocapseg::Error("child process for " + args.front() + " " + args[1] + " failed (status " +
                              std::to_string(status) + ")");
    return output;
}

}  // namespace bench
