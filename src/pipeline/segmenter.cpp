#include "mocapseg/pipeline/segmenter.hpp"

#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/stages/embedding.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/stages/filters.hpp"
#include "mocapseg/stages/kmeans.hpp"

#include <chrono>
#include <cmath>
#include <utility>
#include <sstream>

namespace mocapseg {
namespace {

class StageTimer {
public:
    explicit StageTimer(double& total_ms) : total_ms_(total_ms), start_(std::chrono::steady_clock::now()) {}
    ~StageTimer() {
        total_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count();
    }
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;

private:
    double& total_ms_;
    std::chrono::steady_clock::time_point start_;
};

void require(bool ok, const std::string& message) {
    if (!ok) throw Error("invalid options: " + message);
}

bool odd(int n) { return n % 2 == 1; }

// `value` with as few digits as it needs (std::to_string writes 1e-308 as 0.000000).
std::string shortest(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

std::vector<Segment> segments_of(const std::vector<int>& clip_labels, long frames, int clip_length, double fps) {
    std::vector<Segment> segments;
    for (const LabelRun& run : label_runs(clip_labels)) {
        Segment s;
        s.start_frame = static_cast<long>(run.first) * clip_length + 1;
        s.end_frame = std::min(frames, static_cast<long>(run.first + run.size) * clip_length);
        s.start_s = static_cast<double>(s.start_frame - 1) / fps;
        s.end_s = static_cast<double>(s.end_frame) / fps;
        s.label = run.label;
        segments.push_back(s);
    }
    return segments;
}

}  // namespace

void validate(const Options& o) {
    require(o.clip_length >= 2, "clip length k must be at least 2, got " + std::to_string(o.clip_length));
    require(o.clusters >= 1, "clusters m must be at least 1, got " + std::to_string(o.clusters));
    require(o.variance_kept > 0.0 && o.variance_kept <= 1.0, "variance kept must be in (0, 1], got " + std::to_string(o.variance_kept));
    // The similarity band is ceil(3 sigma) clips wide: beyond 1e6 its width no longer fits an int.
    require(o.sigma > 0.0 && o.sigma <= 1e6, "sigma must be a positive number of clips, at most 1e6, got " + shortest(o.sigma));
    require(o.neighbours >= 1, "neighbours K must be at least 1, got " + std::to_string(o.neighbours));
    require(o.median_window >= 3 && odd(o.median_window), "median window must be odd and at least 3, got " + std::to_string(o.median_window));
    require(o.mode_window >= 1 && odd(o.mode_window), "mode window must be odd and at least 1, got " + std::to_string(o.mode_window));
    require(o.min_segment >= 1, "minimum segment must be at least 1 clip, got " + std::to_string(o.min_segment));
    require(o.restarts >= 1, "k-means restarts must be at least 1, got " + std::to_string(o.restarts));
}

Segmenter::Segmenter(const Options& options, int dimension)
    : options_((validate(options), options)), dimension_(dimension),
      clip_(options.clip_length, dimension), band_(band_width(options.sigma), /*compact=*/true) {
    if (dimension < 1) throw Error("segmenter: feature dimension must be at least 1");
}

void Segmenter::reserve(long frames) { band_.reserve(clip_count(std::max(frames, 0L), options_.clip_length)); }

void Segmenter::push(const double* frame) {
    const Eigen::Map<const Eigen::RowVectorXd> row(frame, dimension_);
    if (!row.allFinite()) {   // one vectorised test; the loop only finds which value for the message
        int c = 0;
        while (std::isfinite(frame[c])) ++c;
        throw Error("features of frame " + std::to_string(frames_ + 1) + " are not finite (value " +
                    std::to_string(c) + ")");
    }
    clip_.row(clip_rows_) = row;
    ++frames_;
    if (++clip_rows_ == options_.clip_length) close_clip();
}

void Segmenter::close_clip() {
    ClipBasis basis;
    {
        StageTimer timer(times_.clip_pca);
        basis = clip_pca(clip_.topRows(clip_rows_), options_.variance_kept);
    }
    StageTimer timer(times_.graph);
    band_.push(std::move(basis));
    clip_rows_ = 0;
}

void Segmenter::add_input_times(double read_ms, double features_ms) {
    times_.read += read_ms;
    times_.features += features_ms;
}

Result Segmenter::finish(double fps) {
    if (!(fps > 0.0) || !std::isfinite(fps)) throw Error("frame rate must be positive and finite, got " + shortest(fps));
    // Times are frame / fps: a tiny rate (a BVH Frame Time of 1e308 s) would make them infinite.
    if (!std::isfinite(static_cast<double>(frames_) / fps))
        throw Error("frame rate " + shortest(fps) + " is too small: the times of " + std::to_string(frames_) +
                    " frames overflow");
    if (clip_rows_ > 0) close_clip();
    const Eigen::Index clips = band_.clips();
    if (clips < 2)
        throw Error("too few frames to segment: " + std::to_string(frames_) + " frames make " + std::to_string(clips) +
                    " clip(s) of " + std::to_string(options_.clip_length) + "; at least 2 clips are needed");
    if (options_.clusters > clips)
        throw Error("clusters m = " + std::to_string(options_.clusters) + " is larger than the number of clips (" +
                    std::to_string(clips) + "); use a smaller --m or a shorter --k");

    Result r;
    r.frames = frames_;
    r.fps = fps;
    r.clips = clips;
    Eigen::SparseMatrix<double> laplacian;   // W is not needed past the graph, L not past its factorisation
    {
        StageTimer timer(times_.graph);
        r.band = band_.finish();
        Graph graph = build_graph(r.band, GraphOptions{options_.sigma, options_.neighbours});
        laplacian.swap(graph.laplacian);   // SparseMatrix has no move assignment
    }
    Embedding embedding;
    {
        StageTimer timer(times_.embedding);
        embedding = spectral_embedding(std::move(laplacian), options_.clusters);
    }
    {
        StageTimer timer(times_.kmeans);
        KMeansOptions km;
        km.clusters = options_.clusters;
        km.restarts = options_.restarts;
        km.seed = options_.seed;
        r.labels_clustered = kmeans(embedding.vectors, km).labels;
    }
    {
        StageTimer timer(times_.filters);
        r.labels_median = adaptive_median_filter(r.labels_clustered, options_.median_window);
        r.labels_mode = mode_filter(r.labels_median, options_.mode_window);
        r.labels_final = merge_short_segments(r.labels_mode, options_.min_segment);
        r.segments = segments_of(r.labels_final, frames_, options_.clip_length, fps);
        for (std::size_t s = 1; s < r.segments.size(); ++s)
            r.cuts.push_back(Cut{r.segments[s].start_frame, r.segments[s].start_s});
    }
    r.times = times_;
    return r;
}

Result segment(const Eigen::MatrixXd& features, double fps, const Options& options) {
    Segmenter segmenter(options, static_cast<int>(features.cols()));
    // Rows are frames; a row-major copy hands each frame over as contiguous values.
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = features;
    for (Eigen::Index f = 0; f < rows.rows(); ++f) segmenter.push(rows.row(f).data());
    return segmenter.finish(fps);
}

Result segment_file(const std::string& path, const Options& options, const InputOptions& input) {
    validate(options);
    MotionSource source(path, input);
    Segmenter segmenter(options, source.dimension());
    segmenter.reserve(source.max_frames());
    std::vector<double> row(static_cast<std::size_t>(source.dimension()));
    try {
        while (source.next(row.data())) segmenter.push(row.data());
        segmenter.add_input_times(1e3 * source.read_seconds(), 1e3 * source.feature_seconds());
        return segmenter.finish(source.fps());
    } catch (const Error& e) {
        if (!e.file().empty()) throw;
        throw Error(path, e.message());   // pipeline errors name the file they came from
    }
}

}  // namespace mocapseg
