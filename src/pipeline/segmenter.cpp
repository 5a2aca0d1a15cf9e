#include "mocapseg/pipeline/segmenter.hpp"

#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/stages/embedding.hpp"
#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/stages/filters.hpp"
#include "mocapseg/stages/kmeans.hpp"

#include <chrono>
#include <cmath>
#include <utility>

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

using detail::shortest;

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

Segmenter::Segmenter(const Options& options, int dimension, Observer* observer)
    : options_((validate(options), options)), dimension_(dimension), observer_(observer),
      clip_(options.clips.length, dimension), band_(band_width(options.graph.sigma), /*compact=*/true) {
    if (dimension < 1) throw Error("segmenter: feature dimension must be at least 1");
}

void Segmenter::reserve(long frames) { band_.reserve(clip_count(std::max(frames, 0L), options_.clips.length)); }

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
    if (++clip_rows_ == options_.clips.length) close_clip();
}

void Segmenter::close_clip() {
    ClipBasis basis;
    {
        StageTimer timer(times_[Stage::clip_pca]);
        basis = clip_pca(clip_.topRows(clip_rows_), options_.pca.variance_kept);
    }
    StageTimer timer(times_[Stage::graph]);
    band_.push(std::move(basis));
    clip_rows_ = 0;
}

void Segmenter::add_input_times(double read_ms, double features_ms) {
    times_[Stage::read] += read_ms;
    times_[Stage::features] += features_ms;
}

Segmentation Segmenter::finish(double fps) {
    if (!(fps > 0.0) || !std::isfinite(fps)) throw Error("frame rate must be positive and finite, got " + shortest(fps));
    // Times are frame / fps: a tiny rate (a BVH Frame Time of 1e308 s) would make them infinite.
    if (!std::isfinite(static_cast<double>(frames_) / fps))
        throw Error("frame rate " + shortest(fps) + " is too small: the times of " + std::to_string(frames_) +
                    " frames overflow");
    // Known from the frame count alone, so checked before the last clip's PCA (a long one with a large k).
    const Eigen::Index clips = band_.clips() + (clip_rows_ > 0 ? 1 : 0);
    const int clip_length = options_.clips.length;
    const int clusters = options_.kmeans.clusters;
    if (clips < 2)
        throw Error("too few frames to segment: " + std::to_string(frames_) + " frames make " + std::to_string(clips) +
                    " clip(s) of " + std::to_string(clip_length) + "; at least 2 clips are needed");
    if (clusters > clips)
        throw Error("clusters m = " + std::to_string(clusters) + " is larger than the number of clips (" +
                    std::to_string(clips) + "); use a smaller --m or a shorter --k");
    if (clip_rows_ > 0) close_clip();

    Observer quiet;
    Observer& observer = observer_ ? *observer_ : quiet;
    Segmentation s;
    s.frames = frames_;
    s.fps = fps;
    s.clips = static_cast<long>(clips);
    Eigen::SparseMatrix<double> laplacian;   // W is not needed past the graph, L not past its factorisation
    {
        StageTimer timer(times_[Stage::graph]);
        const SimilarityBand band = band_.finish();
        observer.on_band(band, clip_length);
        Graph graph = build_graph(band, options_.graph);
        laplacian.swap(graph.laplacian);   // SparseMatrix has no move assignment
    }
    Embedding embedding;
    {
        StageTimer timer(times_[Stage::embedding]);
        embedding = spectral_embedding(std::move(laplacian), clusters);
    }
    std::vector<int> labels;
    {
        StageTimer timer(times_[Stage::kmeans]);
        labels = kmeans(embedding.vectors, options_.kmeans).labels;
    }
    observer.on_labels(LabelStage::clustered, labels);
    {
        StageTimer timer(times_[Stage::filters]);
        const FilterOptions& f = options_.filters;
        labels = adaptive_median_filter(labels, f.median_window);
        observer.on_labels(LabelStage::median, labels);
        labels = mode_filter(labels, f.mode_window);
        observer.on_labels(LabelStage::mode, labels);
        labels = merge_short_segments(labels, f.min_segment);
        observer.on_labels(LabelStage::final, labels);
        s.segments = segments_of(labels, frames_, clip_length, fps);
        for (std::size_t i = 1; i < s.segments.size(); ++i)
            s.cuts.push_back(Cut{s.segments[i].start_frame, s.segments[i].start_s});
    }
    for (const Stage stage : all_stages) observer.on_stage_time(stage, times_[stage]);
    return s;
}

Segmentation segment(const Eigen::MatrixXd& features, double fps, const Options& options, Observer* observer) {
    Segmenter segmenter(options, static_cast<int>(features.cols()), observer);
    // Rows are frames; a row-major copy hands each frame over as contiguous values.
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = features;
    for (Eigen::Index f = 0; f < rows.rows(); ++f) segmenter.push(rows.row(f).data());
    return segmenter.finish(fps);
}

Segmentation segment_file(const std::string& path, const Options& options, const InputOptions& input,
                          Observer* observer) {
    validate(options);
    MotionSource source(path, input);
    Segmenter segmenter(options, source.dimension(), observer);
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
