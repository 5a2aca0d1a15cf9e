// SPDX-License-Identifier: MIT
#pragma once
// What must hold whatever the input, shared by the fuzz harnesses and the tests: every
// segmentation, together with what a mocapseg::Trace saw of its run, satisfies
// result_violation() == "" (which otherwise describes the first broken rule), and every message is
// clean_text().
#include <mocapseg/pipeline/observer.hpp>
#include <mocapseg/pipeline/segmenter.hpp>
#include <mocapseg/stages/label_runs.hpp>

#include <utility>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace invariants {

/// A segmentation and what the pipeline showed of its run, side by side: all the invariants look at.
struct Traced {
    long frames = 0;
    double fps = 0.0;
    long clips = 0;
    std::vector<mocapseg::Cut> cuts;
    std::vector<mocapseg::Segment> segments;
    std::vector<mocapseg::SegmentSummary> summaries;
    std::vector<int> labels_clustered, labels_median, labels_mode, labels_final;
    mocapseg::SimilarityBand band;        // paper method
    mocapseg::KernelBand kernel;          // kernel method
    mocapseg::CutDecisions cut_decisions; // kernel method
    mocapseg::StageTimes times;
};

inline Traced traced(mocapseg::Segmentation s, mocapseg::Trace trace) {
    using mocapseg::LabelStage;
    Traced t;
    t.frames = s.frames;
    t.fps = s.fps;
    t.clips = s.clips;
    t.cuts = std::move(s.cuts);
    t.segments = std::move(s.segments);
    t.summaries = std::move(s.summaries);
    t.labels_clustered = trace.labels(LabelStage::clustered);
    t.labels_median = trace.labels(LabelStage::median);
    t.labels_mode = trace.labels(LabelStage::mode);
    t.labels_final = trace.labels(LabelStage::final);
    t.band = std::move(trace.band);
    t.kernel = std::move(trace.kernel);
    t.cut_decisions = std::move(trace.cuts);
    t.times = trace.times;
    return t;
}

inline Traced traced_segment(const Eigen::MatrixXd& features, double fps, const mocapseg::Options& options) {
    mocapseg::Trace trace;
    mocapseg::Segmentation s = mocapseg::segment(features, fps, options, &trace);
    return traced(std::move(s), std::move(trace));
}

inline Traced traced_segment_file(const std::string& path, const mocapseg::Options& options,
                                  const mocapseg::InputOptions& input = {}) {
    mocapseg::Trace trace;
    mocapseg::Segmentation s = mocapseg::segment_file(path, options, input, &trace);
    return traced(std::move(s), std::move(trace));
}

/// Well-formed UTF-8 without control characters other than line feeds: text that prints as it is
/// on a terminal, in a log and in JSON.
inline bool clean_text(const std::string& text) {
    for (std::size_t i = 0; i < text.size();) {
        const auto lead = static_cast<unsigned char>(text[i]);
        if (lead == '\n' || (lead >= 0x20 && lead < 0x7F)) {
            ++i;
            continue;
        }
        const std::size_t length = lead >= 0xC2 && lead <= 0xDF ? 2 : lead >= 0xE0 && lead <= 0xEF ? 3
                                 : lead >= 0xF0 && lead <= 0xF4 ? 4 : 0;
        if (length == 0 || i + length > text.size()) return false;
        for (std::size_t k = 1; k < length; ++k)
            if ((static_cast<unsigned char>(text[i + k]) & 0xC0) != 0x80) return false;
        i += length;
    }
    return true;
}

inline std::string labels_violation(const std::vector<int>& labels, Eigen::Index clips, int clusters,
                                    const std::string& which) {
    if (static_cast<Eigen::Index>(labels.size()) != clips)
        return which + ": " + std::to_string(labels.size()) + " labels for " + std::to_string(clips) + " clips";
    for (const int label : labels)
        if (label < 0 || label >= clusters)
            return which + ": label " + std::to_string(label) + " outside [0, " + std::to_string(clusters) + ")";
    return "";
}

/// Frames per clip of the run: k for the paper's method, the clip duration at the frame rate for the kernel method.
inline int clip_length(const mocapseg::Options& o, double fps) {
    return o.method == mocapseg::Method::paper ? o.clips.length : mocapseg::kernel_clips(o, fps).clip_length;
}

/// Labels are below this: m clusters for the paper's method, one per segment for the kernel method.
inline int label_limit(const Traced& r, const mocapseg::Options& o) {
    return o.method == mocapseg::Method::paper ? o.kmeans.clusters : static_cast<int>(r.segments.size());
}

inline std::string segments_violation(const Traced& r, const mocapseg::Options& o) {
    const int k = clip_length(o, r.fps);
    const bool paper = o.method == mocapseg::Method::paper;
    const std::vector<mocapseg::Segment>& segments = r.segments;
    if (segments.empty()) return "no segments";
    if (segments.front().start_frame != 1) return "the first segment does not start at frame 1";
    if (segments.back().end_frame != r.frames) return "the last segment does not end at the last frame";
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const mocapseg::Segment& g = segments[s];
        const std::string at = "segment " + std::to_string(s) + ": ";
        if (g.start_frame > g.end_frame) return at + "starts after it ends";
        if (s > 0 && g.start_frame != segments[s - 1].end_frame + 1) return at + "does not start right after the previous one";
        // The final labels are the paper method's k-means clusters, the kernel method's segment numbers.
        const int label = paper ? g.cluster : static_cast<int>(s);
        if (paper && s > 0 && g.cluster == segments[s - 1].cluster) return at + "has the cluster of the previous one";
        if ((g.start_frame - 1) % k != 0) return at + "does not start on a clip boundary";
        if (paper && (g.cluster < 0 || g.cluster >= label_limit(r, o))) return at + "cluster outside [0, m)";
        if (!paper && g.cluster != -1) return at + "has a cluster, which the kernel method does not make";
        if (!std::isfinite(g.start_s) || !std::isfinite(g.end_s)) return at + "times are not finite";
        if (g.start_s != static_cast<double>(g.start_frame - 1) / r.fps || g.end_s != static_cast<double>(g.end_frame) / r.fps)
            return at + "times do not match its frames";
        const Eigen::Index first_clip = (g.start_frame - 1) / k;
        for (long f = g.start_frame; f <= g.end_frame; f += k)
            if (r.labels_final[static_cast<std::size_t>(first_clip + (f - g.start_frame) / k)] != label)
                return at + "label differs from labels_final";
    }
    // Merging stops only when no segment is short or one segment is left.
    if (paper && segments.size() > 1)
        for (const mocapseg::LabelRun& run : mocapseg::label_runs(r.labels_final))
            if (run.size < o.filters.min_segment) return "a segment shorter than min_segment survived the merge";
    return "";
}

inline std::string cuts_violation(const Traced& r, const mocapseg::Options& o) {
    if (r.cuts.size() + 1 != r.segments.size()) return "cuts and segments disagree in number";
    for (std::size_t c = 0; c < r.cuts.size(); ++c) {
        const mocapseg::Cut& cut = r.cuts[c];
        if (cut.frame != r.segments[c + 1].start_frame) return "cut " + std::to_string(c) + " is not a segment start";
        if (cut.frame <= 1 || cut.frame > r.frames) return "cut " + std::to_string(c) + " outside the recording";
        if (c > 0 && cut.frame <= r.cuts[c - 1].frame) return "cuts not strictly increasing";
        if (!std::isfinite(cut.time_s) || cut.time_s != static_cast<double>(cut.frame - 1) / r.fps)
            return "cut " + std::to_string(c) + " time does not match its frame";
        if (o.method == mocapseg::Method::paper ? !std::isnan(cut.score)
                                                : !(cut.score >= o.score.floor && cut.score <= 2.0))
            return "cut " + std::to_string(c) + " score " + std::to_string(cut.score) + " is not the method's (NaN, or floor..2)";
    }
    return "";
}

// The kernel method's kernel: K(i, j) in [0, 1] (up to the float prefix sums' rounding).
inline std::string kernel_violation(const mocapseg::KernelBand& kernel, Eigen::Index clips) {
    if (kernel.clips != clips) return "kernel clips differ from result clips";
    if (kernel.width < 1 || kernel.prefix.size() != static_cast<std::size_t>(kernel.clips) * static_cast<std::size_t>(kernel.width))
        return "kernel size does not match clips x width";
    for (Eigen::Index i = 0; i < kernel.clips; ++i)
        for (int d = 1; d <= kernel.width && i + d < kernel.clips; ++d) {
            const double value = kernel.at(i, d);
            if (!(value >= -1e-4 && value <= 1.0 + 1e-4)) return "kernel value outside [0, 1] (or NaN): " + std::to_string(value);
        }
    return "";
}

// The kernel method's cuts: the floor keeps some of the cuts placed, each scoring the floor to 2,
// and those are the result's cuts.
inline std::string cut_decisions_violation(const Traced& r, const mocapseg::Options& o) {
    const mocapseg::CutDecisions& d = r.cut_decisions;
    if (d.floor != o.score.floor) return "cut decisions report another floor";
    if (d.kept.scores.size() != d.kept.cuts.size()) return "not one score per kept cut";
    if (d.kept.cuts.size() != r.cuts.size()) return "the cuts kept are not the result's cuts";
    const int k = clip_length(o, r.fps);
    for (std::size_t c = 0; c < d.kept.cuts.size(); ++c) {
        if (std::find(d.placed.begin(), d.placed.end(), d.kept.cuts[c]) == d.placed.end()) return "a cut kept was not placed";
        if (!(d.kept.scores[c] >= d.floor && d.kept.scores[c] <= 2.0)) return "a cut kept scores below the floor";
        if (r.cuts[c].frame != d.kept.cuts[c] * k + 1) return "a cut kept is not at the result's cut";
    }
    return "";
}

inline std::string band_violation(const mocapseg::SimilarityBand& band, Eigen::Index clips) {
    if (band.clips != clips) return "band clips differ from result clips";
    if (band.width < 1 || band.stored() != static_cast<std::size_t>(band.clips) * static_cast<std::size_t>(band.width))
        return "band size does not match clips x width";
    for (Eigen::Index i = 0; i < band.clips; ++i)
        for (int d = 1; d <= band.width; ++d) {
            const double value = band.at(i, d);
            if (!(value >= 0.0 && value <= 1.0)) return "band value outside [0, 1] (or NaN): " + std::to_string(value);
            if (i + d >= band.clips && value != 0.0) return "band value past the last clip";
        }
    return "";
}

// Every segment has a behaviour, numbered by first appearance, and a summary of the fixed size with
// finite values and a unit subspace.
inline std::string behaviours_violation(const Traced& r) {
    if (r.summaries.size() != r.segments.size()) return "not one behaviour summary per segment";
    int next_new = 0;
    for (const mocapseg::Segment& g : r.segments) {
        if (g.behaviour < 0 || g.behaviour > next_new) return "behaviours not numbered 0, 1, ... in order of first appearance";
        if (g.behaviour == next_new) ++next_new;
    }
    for (const mocapseg::SegmentSummary& s : r.summaries) {
        const std::size_t d = r.summaries.front().pose.size();
        if (s.pose.size() != d || s.motion.size() != d || s.subspace.size() != d * (d + 1) / 2 + 1)
            return "behaviour summaries of different sizes";
        double norm2 = 0.0;
        for (const auto* values : {&s.pose, &s.motion, &s.subspace})
            for (const float v : *values)
                if (!std::isfinite(v)) return "behaviour summary value not finite";
        for (const float v : s.subspace) norm2 += static_cast<double>(v) * v;
        if (std::abs(norm2 - 1.0) > 1e-3) return "behaviour subspace not of unit norm";
        for (const float v : s.motion)
            if (v < 0) return "behaviour motion profile negative";
    }
    return "";
}

inline std::string result_violation(const Traced& r, const mocapseg::Options& o) {
    if (r.frames < 1) return "no frames";
    if (!(r.fps > 0.0) || !std::isfinite(r.fps)) return "fps is not a positive number";
    const int k = clip_length(o, r.fps);
    if (r.clips != (r.frames + k - 1) / k) return "clip count is not ceil(frames / k)";
    const bool paper = o.method == mocapseg::Method::paper;
    for (const auto& [labels, which] : {std::make_pair(&r.labels_clustered, "labels_clustered"),
                                        std::make_pair(&r.labels_median, "labels_median"),
                                        std::make_pair(&r.labels_mode, "labels_mode"),
                                        std::make_pair(&r.labels_final, "labels_final")}) {
        // The kernel method has no k-means or filters, so it shows only the final labels.
        if (!paper && labels != &r.labels_final) {
            if (!labels->empty()) return std::string(which) + " shown by the kernel method";
            continue;
        }
        const std::string problem = labels_violation(*labels, r.clips, label_limit(r, o), which);
        if (!problem.empty()) return problem;
    }
    int next_new = 0;  // k-means labels are numbered in order of first appearance
    for (const int label : r.labels_clustered) {
        if (label > next_new) return "labels_clustered not numbered in order of first appearance";
        if (label == next_new) ++next_new;
    }
    for (const std::string& problem :
         {segments_violation(r, o), cuts_violation(r, o),
          paper ? band_violation(r.band, r.clips) : kernel_violation(r.kernel, r.clips),
          paper ? std::string() : cut_decisions_violation(r, o), behaviours_violation(r)})
        if (!problem.empty()) return problem;
    return "";
}

}  // namespace invariants
