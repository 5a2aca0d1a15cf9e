// SPDX-License-Identifier: MIT
#pragma once
// The kernel the change-point search compares clips with: the paper's clip similarity (Algorithm 1:
// what kind of movement) blended with a Gaussian of the distance between mean poses (where the body
// is). PCA centres each clip, so Algorithm 1 alone cannot tell clapping seated from clapping
// standing; a pose averaged over a few seconds can, and the averaging keeps the pose of a periodic
// exercise (a jumping jack, a knee raise) steady, so that it is not cut into half-periods.
//
//   mocapseg::ClipMeans means(56);
//   means.push(features.middleRows(0, 15));                  // once per clip, in time order
//   mocapseg::KernelBand k = mocapseg::clip_kernel(std::move(band), means, /*pose window*/ 16, {});
//   double inside = k.block_sum(0, 8);                       // sum of K(i, j) over clips 0..7, i and j
//
//   K(i, j) = (S(i, j) + w exp(-D(i, j) / h)) / (1 + w),     K(i, i) = 1, K in [0, 1],
// where S is Algorithm 1, p_i the mean feature row over the clips within half the pose window of
// clip i (frame-weighted, n_i frames, v_i their mean squared distance from p_i), w the pose weight
// and h the bandwidth in squared feature units (the features are unit quaternions, so h means the
// same for every recording and frame rate). D(i, j) = max(0, |p_i - p_j|^2 - v_i/n_i - v_j/n_j) is
// the squared distance of the two means less what independent frames would give it by chance: for
// smooth motion the correction is negligible (< 0.01 h on the development recordings), while pure
// noise, whose window means wander by chance, gets no pose structure to cut.
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/stages/similarity_band.hpp"

#include <Eigen/Core>

#include <vector>

namespace mocapseg {

/// The kernel's settings; durations in seconds.
struct KernelOptions {
    double clip_duration = 0.125; // s: clip length (15 frames at 120 fps, 4 at 30 fps)
    double pose_window = 2.0;     // s: the mean pose of a clip is taken over this window, centred
    double pose_weight = 3.0;     // w: weight of the pose term against Algorithm 1 (weight 1)
    double pose_bandwidth = 0.25; // h: squared feature distance at which the pose term falls to 1/e

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.clip_duration, OptionField{"clip_duration_s", "clip-duration-s", "kernel method: clip length in seconds",
                                              "clip duration", "positive, at most 60 seconds", 0, 60, true});
        visit(self.pose_window, OptionField{"pose_window_s", "pose-window-s", "kernel method: seconds the mean pose is averaged over",
                                            "pose window", "in [0, 3600] seconds", 0, 3600});
        visit(self.pose_weight, OptionField{"pose_weight", "pose-weight", "kernel method: weight of the pose term against Algorithm 1",
                                            "pose weight", "in [0, 1e6]", 0, 1e6});
        visit(self.pose_bandwidth, OptionField{"pose_bandwidth", "pose-bandwidth",
                                               "kernel method: squared pose distance where the pose term is 1/e",
                                               "pose bandwidth", "positive, at most 1e6", 0, 1e6, true});
    }
};

/// Per-clip sums of the feature rows, of their squared norms, and frame counts: all a later stage
/// needs of the frames (dimension + 1 floats per clip: 15 MB for a million frames at 15 per clip).
class ClipMeans {
public:
    explicit ClipMeans(int dimension = 0) : dimension_(dimension) {}
    void reserve(Eigen::Index clips);
    /// One clip's frames (rows) in time order.
    void push(const Eigen::Ref<const Eigen::MatrixXd>& frames);
    int dimension() const { return dimension_; }
    Eigen::Index clips() const { return static_cast<Eigen::Index>(frames_.size()); }
    int frames(Eigen::Index clip) const { return frames_[static_cast<std::size_t>(clip)]; }
    /// The sum of clip `clip`'s rows (dimension values).
    const float* sum(Eigen::Index clip) const { return &sums_[static_cast<std::size_t>(clip * dimension_)]; }
    /// The sum of the squared norms of clip `clip`'s rows.
    double squares(Eigen::Index clip) const { return squares_[static_cast<std::size_t>(clip)]; }

private:
    int dimension_;
    std::vector<float> sums_;
    std::vector<float> squares_;
    std::vector<int> frames_;
};

/// A kernel inside a temporal band, stored as prefix sums along each row so that the sum of any
/// block of clips costs one lookup per row: prefix[i * width + (d - 1)] = K(i, i+1) + ... + K(i, i+d).
/// Blocks and pairs must lie inside the band (last - first <= width).
struct KernelBand {
    int width = 0;
    Eigen::Index clips = 0;
    std::vector<float> prefix;

    /// K(i, i+1) + ... + K(i, i+d), 0 for d = 0.
    double row(Eigen::Index i, Eigen::Index d) const {
        return d == 0 ? 0.0 : prefix[static_cast<std::size_t>(i * width + (d - 1))];
    }
    /// K(i, i + d) for d = 1..width.
    double at(Eigen::Index i, Eigen::Index d) const { return row(i, d) - row(i, d - 1); }
    /// Sum of K(i, j) over i, j in [first, last) (both orders and the diagonal).
    double block_sum(Eigen::Index first, Eigen::Index last) const;
    /// Sum of K(i, j) over i in [first, middle), j in [middle, last).
    double cross_sum(Eigen::Index first, Eigen::Index middle, Eigen::Index last) const;
    /// Sum of K(i, j) over i in [a, b), j in [c, d), for b <= c (two blocks, not necessarily adjacent).
    double between_sum(Eigen::Index a, Eigen::Index b, Eigen::Index c, Eigen::Index d) const;
};

/// The squared maximum mean discrepancy of the kernel between the clips [a, b) and [c, d), b <= c,
/// d - a <= width: mean K inside each block less twice the mean K between them. 0 for alike blocks,
/// at most 2; both blocks must be non-empty.
double discrepancy(const KernelBand& kernel, Eigen::Index a, Eigen::Index b, Eigen::Index c, Eigen::Index d);

/// The kernel from the raw similarity band (consumed: its memory becomes the result's) and the clips'
/// feature sums; `pose_window_clips` clips (>= 1) are averaged for each mean pose.
KernelBand clip_kernel(SimilarityBand similarity, const ClipMeans& means, int pose_window_clips, const KernelOptions& options);

}  // namespace mocapseg
