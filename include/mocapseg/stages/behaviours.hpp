// SPDX-License-Identifier: MIT
#pragma once
// Behaviours: the segments of one or several recordings grouped so that alike motion gets one id,
// however far apart in time (walk ... jump ... walk) or in which file it happens.
//
//   mocapseg::Segmentation a = mocapseg::segment_file("13_29.amc", options);   // grouped on its own
//   mocapseg::Segmentation b = mocapseg::segment_file("14_14.amc", options);
//   mocapseg::group_behaviours({&a, &b});   // now a and b share one behaviour space
//   // a.segments[0].behaviour == b.segments[0].behaviour: both start with jumping jacks
//
// The pipeline does the summarising while it streams (BehaviourSummariser, fed clip by clip) and
// groups each recording on its own; group_behaviours() regroups several from their summaries.
//
// A segment is summarised by three things, computed from its frames with `trim_s` left out at each
// end (transitions belong to neither behaviour):
//   - pose: its mean feature row;
//   - motion: the mean |x(t) - x(t-1)| of every feature, the profile of which joints move how fast;
//   - subspace: the mean projector a a^T of its clips' leading PCA axes, the directions the motion
//     takes in feature space (unit Frobenius norm).
// Within one recording two segments are alike when
//     (1 - cos(motion_A, motion_B)) / motion_scale + |pose_A - pose_B| / pose_scale <= 1.
// The cosine ignores speed (so a frame rate, or a slower repetition, does not matter) and pose
// separates behaviours whose joints move alike (clap standing vs clap walking). Across recordings the
// pose is not comparable: another subject, another calibration shift the mean angles by more than two
// exercises of one subject differ. There the subspace is used: 1 - <P_A, P_B> / (|P_A| |P_B|) <=
// cross_threshold. README "Behaviours" gives the measurements behind the defaults.
//
// Grouping, in two steps:
//   1. each recording on its own: average-linkage agglomerative clustering on the within-recording
//      dissimilarity, merging while the closest pair of groups is at most 1 on average: the number of
//      behaviours is where alike ends;
//   2. the groups of all recordings: average linkage again, on the mean subspace distance of their
//      segments, merging only groups that share no recording (step 1 already kept those apart) while
//      that mean is at most cross_threshold.
// So a batch never changes how one recording's segments are grouped; it only names the groups alike.
// Ids are 0-based and numbered by first appearance: recording by recording, segment by segment.
//
// Scale. Average linkage is exact on a table of every pair, which grows with the square of what it
// groups; so it is exact up to a size and bounded beyond, where it is a reduction of exact pieces.
//   - Step 2 needs no member pairs: the subspaces have unit norm and are projectors, whose products
//     lie in [0, 1] (so no pair distance is clamped), hence the mean distance of two groups' segment
//     pairs is 1 - <sum_A, sum_B> / (n_A n_B); a group is (sum of its subspaces, count, recordings)
//     and a merge adds sums. Up to 2,048 groups after step 1 (a few hundred recordings of
//     ordinary takes) they are agglomerated at once: exactly, as ever. Beyond, in rounds, each on the
//     groups the one before left: chunks of at most 512 groups, each agglomerated exactly by the same
//     rule, with the groups sorted by their mean subspace's largest entry (alike groups anywhere in
//     the archive meet) or in order of first appearance, round by round, chunk boundaries moving by
//     half a chunk every other pair of rounds; once at most 2,048 groups are left, one last round
//     over all of them. Every merge follows the rule (mean <= cross_threshold, no recording shared),
//     and so does the end whenever that last round is reached (it is unless 16 rounds pass, or four
//     in a row merge nothing, with more than 2,048 groups apart: more distinct behaviours than that).
//     What differs from merging all at once is the order: a chunk merges its closest pair though a
//     closer partner of one of them sits in another chunk, which moves a segment or two where alike
//     is not clear-cut (on the development recordings regrouped in chunks of 16 to 32 groups, 97 to
//     100 % of segment pairs agree). Cost: a round is about groups x 512 x k / 2 multiply-adds
//     (k = d(d+1)/2 + 1) and the largest table is 19 MB whatever the batch; 10,000 recordings take
//     10 to 13 s of one core (mocapseg-bench --only-behaviours; README "Behaviours").
//   - Step 1, for one recording, is exact up to 2,048 segments (the table takes 8 MB); recordings
//     have tens to hundreds (only options that cut at every clip give more). Beyond, the recording is
//     grouped as a batch of its windows of consecutive segments would be: each window of at most
//     2,048 exactly, then the windows' groups by step 2's rounds on within_dissimilarity between the
//     groups' mean summaries (mean pose, mean unit motion profile), never two groups of one window.
//     That keeps every window's exact grouping and joins a behaviour that recurs across windows; a
//     mean pose is nearer than the mean of the poses, so across windows it joins a little more
//     readily. 13,334 segments: 13 s and a process peak of 114 MB (88 MB of it the summaries), where
//     a table of every pair took 155 s and 534 MB (wall times on a loaded machine).
#include "mocapseg/detail/option_field.hpp"
#include "mocapseg/result.hpp"
#include "mocapseg/stages/clip_pca.hpp"

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace mocapseg {

struct BehaviourOptions {
    double motion_scale = 0.086;    // motion-profile cosine distance worth one unit of dissimilarity
    double pose_scale = 0.54;       // mean-pose Euclidean distance worth one unit of dissimilarity
    double cross_threshold = 0.45;  // largest mean subspace distance of one behaviour across recordings
    double trim_s = 0.5;            // seconds left out at each end of a segment

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.motion_scale, OptionField{"behaviour_motion_scale", "behaviour-motion-scale",
                                             "motion-profile cosine distance worth one unit of behaviour dissimilarity",
                                             "behaviour motion scale", "above 0, at most 2", 0, 2, true});
        visit(self.pose_scale, OptionField{"behaviour_pose_scale", "behaviour-pose-scale",
                                           "mean-pose distance worth one unit of behaviour dissimilarity",
                                           "behaviour pose scale", "above 0, at most 1e6", 0, 1e6, true});
        visit(self.cross_threshold, OptionField{"behaviour_cross_threshold", "behaviour-cross-threshold",
                                                "largest mean clip-subspace distance of one behaviour across recordings",
                                                "behaviour cross threshold", "from 0 to 1", 0, 1});
        visit(self.trim_s, OptionField{"behaviour_trim_s", "behaviour-trim-s",
                                       "seconds left out at each end of a segment when it is summarised",
                                       "behaviour trim", "from 0 to 3600 s", 0, 3600});
    }
};

/// Collects, while a recording streams, what summarise() needs: per block of clips the sums of the
/// feature rows and of |x(t) - x(t-1)|, and per clip its leading axis quantised to 8 bits (d bytes).
/// Blocks start as one clip and double in length whenever there would be more than `max_blocks`,
/// so the sums take at most max_blocks x 2d floats (1.8 MB by default) for any length; the axes take
/// d bytes per clip (3.7 MB at a million frames).
class BehaviourSummariser {
public:
    BehaviourSummariser(int dimension, int clip_length, long max_blocks = 4096);

    /// Room for `clips` clips' axes, so that they do not grow by copying; an upper bound will do.
    void reserve(long clips) { axes_.reserve(static_cast<std::size_t>(std::max(clips, 0L) * dimension_)); }

    /// The next clip: its frames (rows, at most clip_length, only the last clip shorter) and its
    /// PCA basis.
    void add_clip(const Eigen::Ref<const Eigen::MatrixXd>& frames, const ClipBasis& basis);

    long frames() const { return frames_; }
    long clips() const { return clips_; }

    /// Summary (result.hpp) of frames first_frame..last_frame (1-based, inclusive) at `fps`, from the blocks that
    /// lie inside it once trim_s is left out at each end (else inside it untrimmed, else that overlap
    /// it). Throws mocapseg::Error if the range is empty or outside the frames added.
    SegmentSummary summarise(long first_frame, long last_frame, double fps, double trim_s) const;

private:
    long block_first_frame(long block) const;   // 1-based
    long block_last_frame(long block) const;

    int dimension_;
    int clip_length_;
    long max_blocks_;
    long clips_per_block_ = 1;
    long frames_ = 0;
    long clips_ = 0;
    std::vector<float> sums_;             // per block: d pose sums, then d motion sums
    std::vector<long> block_frames_;      // frames per block
    std::vector<long> block_steps_;       // frame-to-frame steps per block
    std::vector<std::int8_t> axes_;       // per clip: leading axis x 127, zeros for a held clip
    Eigen::VectorXd last_frame_;          // the previous frame, for the step across clip boundaries
};

/// Dissimilarity of two segments of one recording (see the header comment); 1 is the limit of alike.
double within_dissimilarity(const SegmentSummary& a, const SegmentSummary& b, const BehaviourOptions& options);

/// 1 - <P_A, P_B> / (|P_A| |P_B|), in [0, 1]: 0 for the same directions of motion.
double subspace_distance(const SegmentSummary& a, const SegmentSummary& b);

/// Groups the segments of several recordings: recordings[r][i] summarises segment i of recording r,
/// and the result has the same shape, holding behaviour ids. Throws mocapseg::Error if summaries
/// differ in size.
std::vector<std::vector<int>> group_summaries(const std::vector<std::vector<SegmentSummary>>& recordings,
                                               const BehaviourOptions& options = {});

/// The same for segmentations, each with one summary per segment (as segment_file() makes them):
/// sets every segment's `behaviour` so that equal ids mean alike motion across the whole batch.
/// Throws mocapseg::Error if a segmentation's summaries do not match its segments.
void group_behaviours(const std::vector<Segmentation*>& batch, const BehaviourOptions& options = {});

}  // namespace mocapseg
