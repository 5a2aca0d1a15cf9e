// SPDX-License-Identifier: MIT
#include "mocapseg/pipeline/segmenter.hpp"

#include "mocapseg/stages/clip_pca.hpp"
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/stages/cut_count.hpp"
#include "mocapseg/stages/embedding.hpp"
#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/stages/filters.hpp"
#include "mocapseg/stages/kmeans.hpp"
#include "mocapseg/stages/behaviours.hpp"
#include "mocapseg/stages/change_points.hpp"   // the kernel method's stages
#include "mocapseg/stages/clip_kernel.hpp"
#include "mocapseg/stages/cut_placement.hpp"
#include "mocapseg/stages/cut_score.hpp"
#include "mocapseg/stages/cycle_merge.hpp"
#include "mocapseg/stages/interruptions.hpp"
#include "mocapseg/stages/take_edges.hpp"
#include "mocapseg/stages/transition_merge.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

namespace mocapseg {
namespace {

class StageTimer {
public:
    StageTimer(StageTimes& times, Stage stage) : times_(times), stage_(stage), start_(std::chrono::steady_clock::now()) {}
    ~StageTimer() {
        times_.add(stage_, std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start_).count());
    }
    StageTimer(const StageTimer&) = delete;
    StageTimer& operator=(const StageTimer&) = delete;

private:
    StageTimes& times_;
    Stage stage_;
    std::chrono::steady_clock::time_point start_;
};

using detail::shortest;

// `clustered`: the runs' labels are k-means clusters (paper method), kept as the segments' clusters.
std::vector<Segment> segments_of(const std::vector<LabelRun>& runs, long frames, int clip_length, double fps, bool clustered) {
    std::vector<Segment> segments;
    for (const LabelRun& run : runs) {
        Segment s;
        s.start_frame = static_cast<long>(run.first) * clip_length + 1;
        s.end_frame = std::min(frames, static_cast<long>(run.first + run.size) * clip_length);
        s.start_s = static_cast<double>(s.start_frame - 1) / fps;
        s.end_s = static_cast<double>(s.end_frame) / fps;
        if (clustered) s.cluster = run.label;
        segments.push_back(s);
    }
    return segments;
}

}  // namespace

namespace {

double checked_fps(double fps) {
    if (!(fps > 0.0) || !std::isfinite(fps)) throw Error("frame rate must be positive and finite, got " + shortest(fps));
    return fps;
}

}  // namespace

Segmenter::Segmenter(const Options& options, int dimension, double fps, Observer* observer)
    : options_((validate(options), options)), dimension_(dimension), fps_(checked_fps(fps)),
      kernel_(kernel_clips(options, fps)),
      clip_length_(options.method == Method::paper ? options.clips.length : kernel_.clip_length), observer_(observer),
      means_(options.method == Method::kernel ? dimension : 0), clip_(clip_length_, std::max(dimension, 1)),
      // Both bands follow the recording: offsets past its end hold nothing, so a huge sigma or a
      // segment, score window or band longer than the recording costs nothing.
      band_(options.method == Method::paper ? band_width(options.graph.sigma) : kernel_.band_width, /*compact=*/true),
      summariser_(std::max(dimension, 1), clip_length_) {
    if (dimension < 1) throw Error("segmenter: feature dimension must be at least 1");
}

void Segmenter::reserve(long frames) {
    const Eigen::Index clips = clip_count(std::max(frames, 0L), clip_length_);
    band_.reserve(clips);
    if (options_.method == Method::kernel) means_.reserve(clips);
    summariser_.reserve(static_cast<long>(clips));
}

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
    if (++clip_rows_ == clip_length_) close_clip();
}

void Segmenter::close_clip() {
    ClipBasis basis;
    {
        StageTimer timer(times_, Stage::clip_pca);
        basis = clip_pca(clip_.topRows(clip_rows_), options_.pca.variance_kept);
        if (options_.method == Method::kernel) means_.push(clip_.topRows(clip_rows_));
    }
    {
        StageTimer timer(times_, Stage::behaviours);
        summariser_.add_clip(clip_.topRows(clip_rows_), basis);
    }
    // The band of clip similarities is the first part of the paper's graph and of the kernel.
    StageTimer timer(times_, options_.method == Method::paper ? Stage::graph : Stage::clip_kernel);
    band_.push(std::move(basis));
    clip_rows_ = 0;
}

void Segmenter::add_input_times(double read_ms, double features_ms) {
    times_.add(Stage::read, read_ms);
    times_.add(Stage::features, features_ms);
}

Segmentation Segmenter::finish() { return fit().segment(observer_); }

Fit Segmenter::fit() {
    // Times are frame / fps: a tiny rate (a BVH Frame Time of 1e308 s) would make them infinite.
    if (!std::isfinite(static_cast<double>(frames_) / fps_))
        throw Error("frame rate " + shortest(fps_) + " is too small: the times of " + std::to_string(frames_) +
                    " frames overflow");
    // Known from the frame count alone, so checked before the last clip's PCA (a long one with a large k).
    const Eigen::Index clips = band_.clips() + (clip_rows_ > 0 ? 1 : 0);
    if (clips < 2)
        throw Error("too few frames to segment: " + std::to_string(frames_) + " frames make " + std::to_string(clips) +
                    " clip(s) of " + std::to_string(clip_length_) + "; at least 2 clips are needed");
    if (clip_rows_ > 0) close_clip();
    Observer quiet;
    Observer& observer = observer_ ? *observer_ : quiet;
    Fit fit;
    fit.options_ = options_;
    fit.frames_ = frames_;
    fit.fps_ = fps_;
    fit.clip_length_ = clip_length_;
    fit.clips_ = static_cast<long>(band_.clips());
    if (options_.method == Method::paper) fit_paper(observer, fit);
    else fit_kernel(observer, fit);
    fit.times_ = times_;
    fit.summariser_ = std::move(summariser_);
    return fit;
}

void Segmenter::fit_paper(Observer& observer, Fit& fit) {
    const Eigen::Index clips = band_.clips();
    const int clusters = options_.kmeans.clusters;
    // Each cluster must be able to hold one segment the filters keep (min_segment clips): more
    // clusters cannot all appear, and k-means and the embedding would cost clips x m^2 for nothing.
    const long needed = static_cast<long>(clusters) * options_.filters.min_segment;
    if (needed > clips)
        throw Error("clusters m = " + std::to_string(clusters) + " need at least m x min_segment = " + std::to_string(needed) +
                    " clips (one segment of option 'min_segment' clips each), found " + std::to_string(clips) +
                    "; use a smaller option 'm' or option 'min_segment', or a shorter option 'k'");
    Eigen::SparseMatrix<double> laplacian;   // W is not needed past the graph, L not past its factorisation
    {
        StageTimer timer(times_, Stage::graph);
        const SimilarityBand band = band_.finish();
        observer.on_band(band, clip_length_);
        Graph graph = build_graph(band, options_.graph);
        laplacian.swap(graph.laplacian);   // SparseMatrix has no move assignment
    }
    StageTimer timer(times_, Stage::embedding);
    fit.embedding_ = spectral_embedding(std::move(laplacian), clusters);
}

void Segmenter::fit_kernel(Observer& observer, Fit& fit) {
    const Eigen::Index clips = band_.clips();
    ScoredCuts cuts;
    {   // The kernel band (the largest block, 160 floats a clip) is freed before the copy below.
        KernelBand kernel;
        {
            StageTimer timer(times_, Stage::clip_kernel);
            kernel = clip_kernel(band_.finish(), means_, kernel_.pose_window, options_.kernel);
        }
        observer.on_kernel(kernel, clip_length_);
        std::vector<Eigen::Index> placed;
        {   // The merges are timed with the search: they only thin out its cuts.
            StageTimer timer(times_, Stage::change_points);
            // A low penalty (short behaviours) also cuts what is no change of behaviour: the halves of a
            // periodic one, and transitions between two; the merges remove those cuts again.
            placed = change_points(kernel, kernel_.change_points);
            placed = merge_transitions(merge_cycles(kernel, placed, kernel_.cycles), kernel_.transitions);
        }
        {
            StageTimer timer(times_, Stage::cut_placement);
            placed = place_cuts(means_, placed, kernel_.placement);
        }
        {
            StageTimer timer(times_, Stage::cut_scores);
            // A behaviour cut short by the take's start or end, or interrupting a steady one, is tested
            // like a score, on its own terms.
            placed = split_interruptions(kernel, split_take_edges(kernel, std::move(placed), kernel_.edges), kernel_.interruptions);
            // The shortest segment holds in frames, after placement and with a short last clip.
            const long min_frames = static_cast<long>(std::ceil(options_.change_points.min_segment * fps_ - 1e-9));
            cuts = score_cuts(kernel, drop_short_segments(kernel, placed, kernel_.score.window, min_frames, clip_length_, frames_),
                              kernel_.score);
        }
        observer.on_cuts(CutDecisions{std::move(placed), cuts, kernel_.score.floor});
    }
    // Each segment its own label: the search finds changes, it does not group behaviours.
    fit.labels_.assign(static_cast<std::size_t>(clips), 0);
    for (std::size_t c = 0; c < cuts.cuts.size(); ++c)
        std::fill(fit.labels_.begin() + cuts.cuts[c], fit.labels_.end(), static_cast<int>(c + 1));
    fit.scores_ = cuts.scores;
    // Another number of cuts is placed on the clips' mean features (with_cut_count's cost).
    fit.clip_means_.resize(clips, means_.dimension());
    for (Eigen::Index c = 0; c < clips; ++c)
        for (int d = 0; d < means_.dimension(); ++d)
            fit.clip_means_(c, d) = static_cast<double>(means_.sum(c)[d]) / means_.frames(c);
}

const Embedding& Fit::embedding() const {
    if (options_.method != Method::paper) throw Error("the kernel method has no spectral embedding; see Fit::clip_means()");
    return embedding_;
}

const Eigen::MatrixXd& Fit::clip_means() const {
    if (options_.method != Method::kernel) throw Error("the paper's method keeps no clip means; see Fit::embedding()");
    return clip_means_;
}

Segmentation Fit::segment(Observer* observer) const { return segment(nullptr, observer); }

Segmentation Fit::segment(long cuts, Observer* observer) const { return segment(&cuts, observer); }

Segmentation Fit::segment(const long* cuts, Observer* observer_or_null) const {
    Observer quiet;
    Observer& observer = observer_or_null ? *observer_or_null : quiet;
    StageTimes times = times_;
    std::vector<int> labels;
    std::vector<LabelRun> runs;
    if (options_.method == Method::paper) {
        KMeansResult clustered;
        {
            StageTimer timer(times, Stage::kmeans);
            clustered = kmeans(embedding_.vectors, options_.kmeans);
        }
        labels = std::move(clustered.labels);
        observer.on_labels(LabelStage::clustered, labels);
        StageTimer timer(times, Stage::filters);
        const FilterOptions& f = options_.filters;
        labels = adaptive_median_filter(labels, f.median_window);
        observer.on_labels(LabelStage::median, labels);
        labels = mode_filter(labels, f.mode_window);
        observer.on_labels(LabelStage::mode, labels);
        labels = merge_short_segments(labels, f.min_segment);
        runs = label_runs(labels);
        if (cuts) runs = with_cut_count(embedding_.vectors, std::move(runs), clustered.centers, *cuts, f.min_segment);
    } else {
        labels = labels_;
        runs = label_runs(labels);
        if (cuts) {
            Eigen::MatrixXd centres(static_cast<Eigen::Index>(runs.size()), clip_means_.cols());
            for (std::size_t r = 0; r < runs.size(); ++r)
                centres.row(static_cast<Eigen::Index>(r)) = clip_means_.middleRows(runs[r].first, runs[r].size).colwise().mean();
            runs = with_cut_count(clip_means_, std::move(runs), centres, *cuts, 1);
            for (std::size_t r = 0; r < runs.size(); ++r) runs[r].label = static_cast<int>(r);   // each its own label
        }
    }
    for (const LabelRun& run : runs) std::fill_n(labels.begin() + run.first, run.size, run.label);
    observer.on_labels(LabelStage::final, labels);
    Segmentation s;
    s.frames = frames_;
    s.fps = fps_;
    s.clips = clips();
    s.segments = segments_of(runs, frames_, clip_length_, fps_, options_.method == Method::paper);
    {
        StageTimer timer(times, Stage::behaviours);
        for (const Segment& segment : s.segments)
            s.summaries.push_back(summariser_->summarise(segment.start_frame, segment.end_frame, fps_, options_.behaviours.trim_s));
        group_behaviours({&s}, options_.behaviours);
    }
    // A cut the method made keeps its score; one with_cut_count added, and every cut of the paper's method, has none.
    std::vector<Eigen::Index> own;   // the kernel method's cuts, in clips
    for (const LabelRun& run : label_runs(labels_))
        if (run.first > 0) own.push_back(run.first);
    for (std::size_t i = 1; i < s.segments.size(); ++i) {
        double score = std::numeric_limits<double>::quiet_NaN();
        const auto found = std::find(own.begin(), own.end(), runs[i].first);
        if (found != own.end()) score = scores_[static_cast<std::size_t>(found - own.begin())];
        s.cuts.push_back(Cut{s.segments[i].start_frame, s.segments[i].start_s, score});
    }
    for (const Stage stage : all_stages)
        if (times.ran(stage)) observer.on_stage_time(stage, times[stage]);
    return s;
}

Fit fit(const Eigen::MatrixXd& features, double fps, const Options& options, Observer* observer) {
    Segmenter segmenter(options, static_cast<int>(features.cols()), fps, observer);
    // Rows are frames; a row-major copy hands each frame over as contiguous values.
    const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = features;
    for (Eigen::Index f = 0; f < rows.rows(); ++f) segmenter.push(rows.row(f).data());
    return segmenter.fit();
}

Segmentation segment(const Eigen::MatrixXd& features, double fps, const Options& options, Observer* observer) {
    return fit(features, fps, options, observer).segment(observer);
}

Fit fit_source(MotionSource& source, const Options& options, Observer* observer) {
    validate(options);
    std::vector<double> row(static_cast<std::size_t>(source.dimension()));
    try {
        Segmenter segmenter(options, source.dimension(), source.fps(), observer);
        segmenter.reserve(source.max_frames());
        const std::uintmax_t size = source.input_bytes().value_or(0);
        while (source.next(row.data())) {
            segmenter.push(row.data());
            // A power of two: a mask, not a division, per frame.
            if (observer && (segmenter.frames() & 4095) == 0) observer->on_input(segmenter.frames(), source.bytes_read(), size);
        }
        if (observer) observer->on_input(segmenter.frames(), source.bytes_read(), size);
        segmenter.add_input_times(1e3 * source.read_seconds(), 1e3 * source.feature_seconds());
        return segmenter.fit();
    } catch (const Error& e) {
        if (!e.file().empty()) throw;
        throw Error(source.path(), e.message());   // pipeline errors name the input they came from
    }
}

Segmentation segment_source(MotionSource& source, const Options& options, Observer* observer) {
    return fit_source(source, options, observer).segment(observer);
}

Fit fit_file(const std::string& path, const Options& options, const InputOptions& input, Observer* observer) {
    validate(options);   // before the file is opened
    MotionSource source(path, input);
    return fit_source(source, options, observer);
}

Segmentation segment_file(const std::string& path, const Options& options, const InputOptions& input,
                          Observer* observer) {
    return fit_file(path, options, input, observer).segment(observer);
}

}  // namespace mocapseg
