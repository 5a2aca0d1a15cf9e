// SPDX-License-Identifier: MIT
// mocapseg-bench: how fast the default pipeline is, stage by stage, and how it scales.
//
//   mocapseg-bench                                  # 10,616-frame case + scaling sweep 1e4, 1e5, 1e6 frames
//   mocapseg-bench --runs 20 --skip-scaling --json bench.json
//   mocapseg-bench --sizes 10000,100000 --cmu /path/to/cmu86
//   mocapseg-bench --only-behaviours --shared-recordings 100,1000,10000 --many-segments-frames 200000
//
// The 10,616-frame case is CMU 86_01 + 86_09 + 86_01 again (cut to 10,616 frames) when the CMU data
// is present, else the synthetic generator's motion; either is written to a temporary AMC first so
// that parsing is timed too. Every figure is for one thread: the pipeline is single-threaded and the
// benchmark checks that no other thread appears. Each size of the sweep runs in a fresh process (this
// binary re-executed with the hidden --child option) so that its peak resident memory is its own.
//
// Archives on a Dask cluster against `mocapseg-cli -j N`: bench/dask_archive.py (README "Archives").
#include "batch_memory.hpp"
#include "bench_input.hpp"
#include "children.hpp"
#include "end_to_end.hpp"
#include "measure.hpp"

#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/pipeline/options.hpp"
#include "mocapseg/stages/graph.hpp"

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <unistd.h>

namespace {

using namespace bench;
using json = nlohmann::json;

constexpr long kCaseFrames = 10616;
constexpr double kCaseTargetMs = 30.0;          // end to end, median
constexpr double kLinearTarget = 1.5;           // time per frame, largest size over smallest
constexpr double kMemoryTargetMb = 100.0;       // peak resident memory at 1,000,000 frames
constexpr double kMethodRatioTarget = 1.3;     // default (kernel) method end to end over --method paper, same run
constexpr long kMemoryTargetFrames = 1000000;
constexpr long kSweepFrameBudget = 2000000;     // a child repeats its size until about this many frames

// ---- the scaling sweep ---------------------------------------------------------------------------

struct SweepRow {
    long frames = 0;
    std::uintmax_t bytes = 0;
    json child;
    double per_frame_us(const char* field) const {
        return 1e3 * child["wall"][field].get<double>() / static_cast<double>(frames);
    }
};

std::vector<SweepRow> run_sweep(const MotionWriter& writer, const mocapseg::TemporaryFolder& dir,
                                const std::vector<long>& sizes, int runs) {
    std::vector<SweepRow> rows;
    for (const long frames : sizes) {
        const std::uintmax_t needed = writer.estimated_bytes(frames) + (std::uintmax_t{64} << 20);
        const std::uintmax_t available = std::filesystem::space(dir.path()).available;
        if (available < needed) {
            std::cerr << "skipping " << frames << " frames: needs about " << needed / (1 << 20) << " MB in "
                      << dir.path().string() << ", " << available / (1 << 20) << " MB free\n";
            continue;
        }
        std::cerr << "scaling: " << frames << " frames ...\n";
        const MotionFile file = writer.write("sweep", frames);
        const long child_runs = std::clamp<long>(kSweepFrameBudget / frames, 1, runs);
        SweepRow row;
        row.frames = frames;
        row.bytes = file.bytes;
        row.child = json::parse(
            run_self({"--child", file.amc, "--child-asf", file.asf, "--runs", std::to_string(child_runs)}));
        std::filesystem::remove(file.amc);
        rows.push_back(std::move(row));
    }
    return rows;
}

// ---- printing ------------------------------------------------------------------------------------

std::string fixed(double value, int decimals) { return std::isnan(value) ? "-" : mocapseg::detail::fixed(value, decimals); }

std::string pad(const std::string& text, std::size_t width, bool left = false) {
    if (text.size() >= width) return text;
    const std::string space(width - text.size(), ' ');
    return left ? text + space : space + text;
}

void print_stage_line(const std::string& name, const Stats& s, const std::string& note = "") {
    std::cout << pad(name, 28, true) << pad(fixed(s.median, 2), 10) << pad(fixed(s.min, 2), 10)
              << pad(fixed(s.max, 2), 10) << pad(fixed(s.cpu_median, 2), 10) << (note.empty() ? "" : "   " + note)
              << '\n';
}

const char* verdict(bool ok) { return ok ? "met" : "MISSED"; }

void write_report(const json& report, const std::string& path) {
    if (path.empty()) return;
    std::ofstream out(path);
    out << report.dump(2) << '\n';
    if (!out.flush()) throw mocapseg::Error(path, "cannot write the report");
}

/// The behaviours stage at scale, each run in a fresh process: --shared-behaviours over synthetic
/// archives of `recordings`, and one recording of `frames` frames cut into as many segments as it
/// has clips. Prints a table and returns the rows.
json behaviours_runs(const MotionWriter& writer, const std::vector<int>& recordings, long frames) {
    json rows = {{"shared", json::array()}};
    if (!recordings.empty())
        std::cout << "\n--shared-behaviours over synthetic archives (bench/shared_behaviours.hpp; peak RSS includes\n"
                  << "the summaries, resident before grouping as 'input')\n"
                  << pad("recordings", 11) << pad("segments", 10) << pad("behaviours", 11) << pad("ms", 11) << pad("cpu ms", 11)
                  << pad("input MB", 10) << pad("peak MB", 9) << "  checksum\n";
    for (const int count : recordings) {
        std::cerr << "shared behaviours: " << count << " recordings ...\n";
        const json row = json::parse(run_self({"--child-archive", std::to_string(count)}));
        std::cout << pad(std::to_string(count), 11) << pad(std::to_string(row["segments"].get<long>()), 10)
                  << pad(std::to_string(row["behaviours"].get<long>()), 11) << pad(fixed(row["ms"].get<double>(), 1), 11)
                  << pad(fixed(row["cpu_ms"].get<double>(), 1), 11) << pad(fixed(row["input_rss_mb"].get<double>(), 1), 10) << pad(fixed(row["peak_rss_mb"].get<double>(), 1), 9)
                  << "  " << row["checksum"].get<std::string>() << '\n';
        rows["shared"].push_back(row);
    }
    if (frames > 0) {
        std::cerr << "many segments: " << frames << " frames ...\n";
        const MotionFile file = writer.write("many-segments", frames);
        const json row = json::parse(run_self({"--child-many-segments", file.amc, "--child-asf", file.asf}));
        std::filesystem::remove(file.amc);
        std::cout << "\none recording of " << frames << " frames, --min-segment-s 1e-9 --penalty-s 1e-9 --score-floor 0\n"
                  << "--cycle-piece-s 0 --transition-s 0: "
                  << row["segments"].get<long>() << " segments, " << row["behaviours"].get<long>() << " behaviours;\n"
                  << "behaviours stage " << fixed(row["behaviours_ms"].get<double>(), 1) << " ms of "
                  << fixed(row["total_ms"].get<double>(), 1) << " ms; peak RSS " << fixed(row["peak_rss_mb"].get<double>(), 1)
                  << " MB\n";
        rows["many_segments"] = row;
    }
    return rows;
}

// The 10,616-frame case, both methods end to end and the default's stages: prints the table and
// returns the report's first part.
json report_case(const MotionWriter& writer, const MotionFile& case_file, int runs, double load_before) {
    const mocapseg::Options options;

    const EndToEnd end_to_end = time_end_to_end(case_file, options, runs);
    mocapseg::Options paper_options;
    paper_options.method = mocapseg::Method::paper;
    const EndToEnd paper = time_end_to_end(case_file, paper_options, runs);
    const std::vector<StageResult>& stages = end_to_end.stages;
    const int threads_after_case = thread_count();

    std::cout << "mocapseg-bench: " << writer.description() << ", " << kCaseFrames << " frames ("
              << fixed(static_cast<double>(case_file.bytes) / 1e6, 1) << " MB of AMC), " << end_to_end.clips
              << " clips, " << end_to_end.cuts << " cuts\n"
              << "default (kernel) method: clips of " << options.kernel.clip_duration << " s, penalty "
              << options.change_points.penalty << " s, segments " << options.change_points.min_segment << " to "
              << options.change_points.max_segment << " s; --method paper: k = " << paper_options.clips.length
              << ", m = " << paper_options.kmeans.clusters << ", sigma = " << paper_options.graph.sigma << " clips (band "
              << mocapseg::band_width(paper_options.graph.sigma) << "), K = " << paper_options.graph.neighbours << "; "
              << runs << " runs after 1 warm-up\n"
              << "threads: Eigen " << Eigen::nbThreads() << ", process " << threads_after_case
              << "; load average " << fixed(load_before, 2)
              << " before the case (on a loaded machine trust min more than median)\n\n";

    std::cout << pad("stage (in segment_file)", 28, true) << pad("median", 10) << pad("min", 10) << pad("max", 10)
              << pad("cpu", 10) << "   (ms, as the segmenter times them; cpu = median thread CPU time)\n";
    Stats sum;
    for (const StageResult& s : stages) {
        print_stage_line(s.name, s.stats);
        sum.median += s.stats.median;
        sum.min += s.stats.min;
        sum.max += s.stats.max;
        sum.cpu_median += s.stats.cpu_median;
    }
    print_stage_line("sum of stages", sum);
    const bool case_ok = end_to_end.stats.median <= kCaseTargetMs;
    print_stage_line("end to end (segment_file)", end_to_end.stats,
                     std::string("target <= ") + fixed(kCaseTargetMs, 0) + " ms median: " + verdict(case_ok));
    print_stage_line("paper method end to end", paper.stats);
    // The kernel method may cost at most 1.3 times the paper's method, measured in the same run.
    const double ratio = std::min(end_to_end.stats.median / paper.stats.median, end_to_end.stats.min / paper.stats.min);
    const bool ratio_ok = ratio <= kMethodRatioTarget;
    std::cout << "default over paper method: " << fixed(end_to_end.stats.median / paper.stats.median, 2) << "x (median), "
              << fixed(end_to_end.stats.min / paper.stats.min, 2) << "x (min); target <= " << fixed(kMethodRatioTarget, 1)
              << "x: " << verdict(ratio_ok) << "\n";
    std::cout << "deterministic (same cuts and labels every run): "
              << (end_to_end.deterministic && paper.deterministic ? "yes" : "NO") << "\n";

    json report = {
        {"input", {{"source", writer.description()}, {"frames", kCaseFrames}, {"amc_bytes", case_file.bytes},
                   {"clips", end_to_end.clips}, {"cuts", end_to_end.cuts}}},
        {"options", {{"method", "kernel"}, {"clip_duration_s", options.kernel.clip_duration},
                     {"penalty_s", options.change_points.penalty}, {"min_segment_s", options.change_points.min_segment},
                     {"max_segment_s", options.change_points.max_segment}}},
        {"paper_options", {{"k", paper_options.clips.length}, {"m", paper_options.kmeans.clusters},
                           {"sigma", paper_options.graph.sigma}, {"K", paper_options.graph.neighbours},
                           {"band", mocapseg::band_width(paper_options.graph.sigma)}}},
        {"machine", {{"cpus", sysconf(_SC_NPROCESSORS_ONLN)}, {"eigen_threads", Eigen::nbThreads()},
                     {"process_threads", threads_after_case}, {"load_before", load_before}}},
        {"runs", runs},
        {"end_to_end", to_json(end_to_end.stats)},
        {"end_to_end_stage_times_ms", to_json(end_to_end.median_times)},
        {"paper_end_to_end", to_json(paper.stats)},
        {"paper_end_to_end_stage_times_ms", to_json(paper.median_times)},
        {"deterministic", end_to_end.deterministic && paper.deterministic},
        {"targets", {{"end_to_end_median_ms", kCaseTargetMs}, {"end_to_end_met", case_ok},
                     {"over_paper_max", kMethodRatioTarget}, {"over_paper", ratio}, {"over_paper_met", ratio_ok}}}};
    for (const StageResult& s : stages) report["stages"].push_back({{"stage", s.name}, {"stats", to_json(s.stats)}});

    return report;
}

// The scaling sweep, each size in a fresh process: prints the table and the linearity and memory
// verdicts, and adds them to `report`.
void report_sweep(const std::vector<SweepRow>& sweep, json& report) {
    if (sweep.empty()) return;
    std::cout << "\nscaling (each size in a fresh process; wall = segment_file from AMC on disk to cuts;\n"
              << "peak RSS = VmHWM of the child after its first run)\n"
              << pad("frames", 10) << pad("clips", 8) << pad("AMC MB", 9) << pad("runs", 6)
              << pad("median ms", 12) << pad("min ms", 11) << pad("cpu ms", 11) << pad("us/frame", 10) << pad("(min)", 8)
              << pad("peak RSS MB", 13) << pad("threads", 9) << '\n';
    for (const SweepRow& row : sweep) {
        const json& c = row.child;
        std::cout << pad(std::to_string(row.frames), 10) << pad(std::to_string(c["clips"].get<long>()), 8)
                  << pad(fixed(static_cast<double>(row.bytes) / 1e6, 1), 9)
                  << pad(std::to_string(c["wall"]["runs"].get<int>()), 6)
                  << pad(fixed(c["wall"]["median_ms"].get<double>(), 1), 12)
                  << pad(fixed(c["wall"]["min_ms"].get<double>(), 1), 11)
                  << pad(fixed(c["wall"]["cpu_median_ms"].get<double>(), 1), 11)
                  << pad(fixed(row.per_frame_us("median_ms"), 3), 10) << pad(fixed(row.per_frame_us("min_ms"), 3), 8)
                  << pad(fixed(c["peak_rss_mb"].get<double>(), 1), 13)
                  << pad(std::to_string(c["threads"].get<int>()), 9) << '\n';
        json entry = c;
        entry["amc_bytes"] = row.bytes;
        entry["us_per_frame_median"] = row.per_frame_us("median_ms");
        entry["us_per_frame_min"] = row.per_frame_us("min_ms");
        report["scaling"].push_back(entry);
    }
    const SweepRow& smallest = sweep.front();
    const SweepRow& largest = sweep.back();
    if (sweep.size() > 1) {
        const double growth_median = largest.per_frame_us("median_ms") / smallest.per_frame_us("median_ms");
        const double growth_min = largest.per_frame_us("min_ms") / smallest.per_frame_us("min_ms");
        const bool linear_ok = std::min(growth_median, growth_min) <= kLinearTarget;
        std::cout << "time per frame at " << largest.frames << " over " << smallest.frames << " frames: "
                  << fixed(growth_median, 2) << "x (median), " << fixed(growth_min, 2) << "x (min); target <= "
                  << fixed(kLinearTarget, 1) << "x: " << verdict(linear_ok) << '\n';
        report["targets"]["linear_growth_max"] = kLinearTarget;
        report["targets"]["linear_growth_median"] = growth_median;
        report["targets"]["linear_growth_min"] = growth_min;
        report["targets"]["linear_growth_met"] = linear_ok;
    }
    for (const SweepRow& row : sweep)
        if (row.frames == kMemoryTargetFrames) {
            const double rss = row.child["peak_rss_mb"].get<double>();
            std::cout << "peak resident memory at " << row.frames << " frames: " << fixed(rss, 1)
                      << " MB; target <= " << fixed(kMemoryTargetMb, 0) << " MB: " << verdict(rss <= kMemoryTargetMb) << '\n';
            report["targets"]["peak_rss_mb_max"] = kMemoryTargetMb;
            report["targets"]["peak_rss_met"] = rss <= kMemoryTargetMb;
        }
}

// A batch's peak memory (mocapseg-cli -j 2 over 1, 2, 4 ... copies of one long file; the peak may grow
// to two pipelines, not with the files): prints the rows and the verdict, and adds them to `report`.
void report_batch_memory(const MotionWriter& writer, const std::vector<int>& batch_files, long batch_frames, json& report) {
    const MotionFile long_file = writer.write("batch", batch_frames);
    const json rows = batch_memory(MOCAPSEG_BENCH_CLI, long_file, batch_files);
    std::filesystem::remove(long_file.amc);
    double worst = 0.0;
    std::cout << "batch peak resident memory, mocapseg-cli -j 2, files of " << batch_frames << " frames:\n";
    for (const json& row : rows) {
        std::cout << pad(std::to_string(row["files"].get<int>()), 6) << " files "
                  << pad(fixed(row["peak_rss_mb"].get<double>(), 1), 8) << " MB "
                  << pad(fixed(row["over_one_file"].get<double>(), 2), 6) << "x one file\n";
        worst = std::max(worst, row["over_one_file"].get<double>());
    }
    std::cout << "batch peak over one file's: " << fixed(worst, 2) << "x; target <= " << fixed(kBatchMemoryTarget, 1)
              << "x: " << verdict(worst <= kBatchMemoryTarget) << '\n';
    report["batch_memory"] = rows;
    report["targets"]["batch_memory_max"] = kBatchMemoryTarget;
    report["targets"]["batch_memory_met"] = worst <= kBatchMemoryTarget;
}

}  // namespace

int main(int argc, char** argv) {
    Eigen::setNbThreads(1);   // a no-op unless Eigen was built with OpenMP; the pipeline is single-threaded
    int runs = 10;
    std::vector<long> sizes{10000, 100000, 1000000};
    bool skip_scaling = false;
    std::string cmu_dir = MOCAPSEG_BENCH_CMU_DATA;
    std::string json_path;
    std::string temp_parent = std::filesystem::temp_directory_path().string();
    std::string child_amc;
    std::string child_asf;
    std::vector<int> batch_files{1, 2, 4, 8, 16};
    std::vector<int> shared_counts{100, 1000, 10000};
    long many_segments_frames = 200000;
    bool only_behaviours = false;
    int child_archive = 0;
    std::string child_many_segments;
    long batch_frames = kMemoryTargetFrames;

    CLI::App app{"Benchmarks the mocapseg pipeline (default options, one thread): the 10,616-frame case end to "
                 "end and stage by stage, then a scaling sweep with each size in a fresh process."};
    app.add_option("--runs", runs, "Timed runs per measurement, after one warm-up")->check(CLI::Range(1, 1000))
        ->capture_default_str();
    app.add_option("--sizes", sizes, "Frame counts of the scaling sweep")->delimiter(',')->check(CLI::Range(30L, 100000000L))
        ->capture_default_str();
    app.add_flag("--skip-scaling", skip_scaling, "Only the 10,616-frame case");
    app.add_option("--cmu", cmu_dir, "Folder with 86.asf, 86_01.amc, 86_09.amc; synthetic motion if absent")
        ->capture_default_str();
    app.add_option("--json", json_path, "Also write a machine-readable report to FILE");
    app.add_option("--tmp", temp_parent, "Where the temporary AMC files go (1e6 frames take about 800 MB)")
        ->capture_default_str();
    app.add_option("--batch-files", batch_files, "File counts of the batch-memory runs (mocapseg-cli -j 2; none: skip)")
        ->delimiter(',')->check(CLI::Range(1, 1000))->capture_default_str();
    app.add_option("--batch-frames", batch_frames, "Frames of the batch-memory runs' file")->check(CLI::Range(30L, 100000000L))
        ->capture_default_str();
    app.add_option("--shared-recordings", shared_counts,
                   "Synthetic recordings of the --shared-behaviours runs, each in a fresh process (none: skip)")
        ->delimiter(',')->check(CLI::Range(1, 100000))->capture_default_str();
    app.add_option("--many-segments-frames", many_segments_frames,
                   "Frames of the recording cut into as many segments as it has clips (0: skip)")
        ->check(CLI::Range(0L, 100000000L))->capture_default_str();
    app.add_flag("--only-behaviours", only_behaviours, "Only the behaviours stage's runs (shared behaviours, many segments)");
    app.add_option("--child-archive", child_archive, "internal: group this many synthetic recordings")->group("");
    app.add_option("--child-many-segments", child_many_segments, "internal: segment this AMC into many segments")->group("");
    app.add_option("--child", child_amc, "internal: run one size of the sweep on this AMC")->group("");
    app.add_option("--child-asf", child_asf, "internal: the child's skeleton")->group("");
    CLI11_PARSE(app, argc, argv);

    try {
        if (!child_amc.empty()) {
            std::cout << run_child_job(child_amc, child_asf, runs).dump() << '\n';
            return 0;
        }
        if (child_archive > 0) {
            std::cout << run_archive_child(child_archive).dump() << '\n';
            return 0;
        }
        if (!child_many_segments.empty()) {
            std::cout << run_many_segments_child(child_many_segments, child_asf).dump() << '\n';
            return 0;
        }
        const double load_before = load_average();
        const mocapseg::TemporaryFolder dir("mocapseg-bench-", temp_parent);
        const MotionWriter writer(cmu_dir, dir);
        if (only_behaviours) {
            const json report = {{"behaviours", behaviours_runs(writer, shared_counts, many_segments_frames)}};
            write_report(report, json_path);
            return 0;
        }
        const MotionFile case_file = writer.write("case", kCaseFrames);
        json report = report_case(writer, case_file, runs, load_before);
        if (!skip_scaling) report_sweep(run_sweep(writer, dir, sizes, runs), report);
        report["behaviours"] = behaviours_runs(writer, shared_counts, many_segments_frames);
        if (!batch_files.empty()) report_batch_memory(writer, batch_files, batch_frames, report);
        report["machine"]["load_after"] = load_average();
        std::cout << "\nload average after: " << fixed(report["machine"]["load_after"].get<double>(), 2) << "\n";
        write_report(report, json_path);
    } catch (const std::exception& error) {
        std::cerr << "mocapseg-bench: " << error.what() << '\n';
        return 1;
    }
    return 0;
}
