// SPDX-License-Identifier: MIT
#include "mocapseg/stages/behaviours.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <map>
#include <string>

namespace mocapseg {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();
const float kSqrt2 = static_cast<float>(std::sqrt(2.0));   // off-diagonal weight of a packed Frobenius product

// Agglomerative clustering by nearest-neighbour chains: `score(a, b)` (a < b, both open) is the
// linkage of two current clusters, normalised so that 1 is the largest that may merge; `merge(a, b)`
// folds cluster b into a. Both linkages used here are reducible (a merged cluster is no nearer to a
// third than the nearer of its parts), so merging mutual nearest neighbours, in whatever order, gives
// the clusters that merging the globally closest pair first gives, with O(n^2) score calls in all
// rather than a rescan of every cluster that pointed at a merged one; and a cluster whose nearest is
// above 1 can never merge again, so it leaves the search. Returns, per item, the slot of its final
// cluster. Ties go to the previous link of the chain, then to the lowest index, so the result is
// deterministic.
template <class Score, class Merge>
std::vector<std::size_t> agglomerate(std::size_t n, Score score, Merge merge) {
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    std::vector<std::size_t> parent(n);
    for (std::size_t i = 0; i < n; ++i) parent[i] = i;
    std::vector<char> open(n, 1);
    const auto pair_score = [&](std::size_t a, std::size_t b) { return a < b ? score(a, b) : score(b, a); };
    std::vector<std::size_t> chain;
    for (std::size_t first_open = 0;;) {
        if (chain.empty()) {
            while (first_open < n && !open[first_open]) ++first_open;
            if (first_open == n) break;
            chain.push_back(first_open);
        }
        const std::size_t top = chain.back();
        const std::size_t previous = chain.size() > 1 ? chain[chain.size() - 2] : none;
        std::size_t nearest = previous;
        double least = previous == none ? kInfinity : pair_score(top, previous);
        for (std::size_t j = 0; j < n; ++j) {
            if (j == top || j == previous || !open[j]) continue;
            const double s = pair_score(top, j);
            if (s < least || (s == least && nearest != previous && j < nearest)) {
                least = s;
                nearest = j;
            }
        }
        if (nearest == none || !(least <= 1.0)) {   // nothing it may merge with, now or later
            open[top] = 0;
            chain.pop_back();
            continue;
        }
        if (nearest != previous) {
            chain.push_back(nearest);
            continue;
        }
        chain.resize(chain.size() - 2);   // mutual nearest neighbours
        const std::size_t a = std::min(top, previous), b = std::max(top, previous);
        merge(a, b);
        open[b] = 0;
        parent[b] = a;
    }
    std::vector<std::size_t> slot(n);
    for (std::size_t i = 0; i < n; ++i) {
        std::size_t root = i;
        while (parent[root] != root) root = parent[root];
        slot[i] = root;
    }
    return slot;
}

// Index of pair (i, j), i < j, in a packed strict upper triangle of n x n.
std::size_t pair_index(std::size_t n, std::size_t i, std::size_t j) { return i * (2 * n - i - 1) / 2 + (j - i - 1); }

// Labels from 0 in order of first appearance, for the slots agglomerate() returns.
std::vector<int> numbered(const std::vector<std::size_t>& slots) {
    std::map<std::size_t, int> number;
    std::vector<int> labels;
    for (const std::size_t s : slots) labels.push_back(number.emplace(s, static_cast<int>(number.size())).first->second);
    return labels;
}

// Step 1: one recording's segments, average linkage on within_dissimilarity.
std::vector<int> group_recording(const std::vector<SegmentSummary>& segments, const BehaviourOptions& options) {
    const std::size_t n = segments.size();
    // Sums of pair dissimilarities between clusters; the averages divide by the product of the sizes.
    std::vector<float> sums(n < 2 ? 0 : n * (n - 1) / 2);
    for (std::size_t i = 0; i < n; ++i)
        for (std::size_t j = i + 1; j < n; ++j)
            sums[pair_index(n, i, j)] = static_cast<float>(within_dissimilarity(segments[i], segments[j], options));
    std::vector<double> size(n, 1.0);
    const auto sum = [&](std::size_t a, std::size_t b) -> float& { return sums[a < b ? pair_index(n, a, b) : pair_index(n, b, a)]; };
    return numbered(agglomerate(
        n, [&](std::size_t a, std::size_t b) { return sum(a, b) / (size[a] * size[b]); },
        [&](std::size_t a, std::size_t b) {
            for (std::size_t z = 0; z < n; ++z)
                if (z != a && z != b) sum(a, z) += sum(b, z);
            size[a] += size[b];
        }));
}

void require_size(const std::vector<float>& values, std::size_t expected, const char* what, std::size_t recording,
                  std::size_t segment) {
    if (values.size() != expected)
        throw Error("group_summaries: expected a " + std::string(what) + " of " + std::to_string(expected) +
                    " values in every summary, found " + std::to_string(values.size()) + " (recording " +
                    std::to_string(recording + 1) + ", segment " + std::to_string(segment + 1) + ")");
}

double dot(const std::vector<float>& a, const std::vector<float>& b) {
    double s = 0.0;
    for (std::size_t i = 0; i < a.size(); ++i) s += static_cast<double>(a[i]) * b[i];
    return s;
}

}  // namespace

BehaviourSummariser::BehaviourSummariser(int dimension, int clip_length, long max_blocks)
    : dimension_(dimension), clip_length_(clip_length), max_blocks_(max_blocks), last_frame_(dimension) {
    if (dimension < 1) throw Error("behaviour summariser: feature dimension must be at least 1");
    if (clip_length < 1) throw Error("behaviour summariser: clip length must be at least 1");
    if (max_blocks < 2) throw Error("behaviour summariser: at least 2 blocks are needed");
}

void BehaviourSummariser::add_clip(const Eigen::Ref<const Eigen::MatrixXd>& frames, const ClipBasis& basis) {
    const Eigen::Index d = dimension_;
    if (frames.cols() != d || frames.rows() < 1 || frames.rows() > clip_length_ ||
        (frames_ % clip_length_) != 0)
        throw Error("behaviour summariser: expected a clip of 1.." + std::to_string(clip_length_) + " frames of " +
                    std::to_string(d) + " values after whole clips, found " + std::to_string(frames.rows()) + " x " +
                    std::to_string(frames.cols()) + " after " + std::to_string(frames_) + " frames");
    if (basis.axes.cols() > 0 && basis.axes.rows() != d)
        throw Error("behaviour summariser: expected a basis of dimension " + std::to_string(d) + ", found " +
                    std::to_string(basis.axes.rows()));
    long block = clips_ / clips_per_block_;
    if (block == max_blocks_) {   // coarsen: pairs of blocks become one, half as many
        const long kept = max_blocks_ / 2;
        for (long b = 0; b < kept; ++b) {
            for (Eigen::Index k = 0; k < 2 * d; ++k)
                sums_[static_cast<std::size_t>(b * 2 * d + k)] =
                    sums_[static_cast<std::size_t>(2 * b * 2 * d + k)] + sums_[static_cast<std::size_t>((2 * b + 1) * 2 * d + k)];
            block_frames_[static_cast<std::size_t>(b)] =
                block_frames_[static_cast<std::size_t>(2 * b)] + block_frames_[static_cast<std::size_t>(2 * b + 1)];
            block_steps_[static_cast<std::size_t>(b)] =
                block_steps_[static_cast<std::size_t>(2 * b)] + block_steps_[static_cast<std::size_t>(2 * b + 1)];
        }
        sums_.resize(static_cast<std::size_t>(kept * 2 * d));
        block_frames_.resize(static_cast<std::size_t>(kept));
        block_steps_.resize(static_cast<std::size_t>(kept));
        clips_per_block_ *= 2;
        block = clips_ / clips_per_block_;
    }
    if (block == static_cast<long>(block_frames_.size())) {
        sums_.resize(sums_.size() + static_cast<std::size_t>(2 * d), 0.0f);
        block_frames_.push_back(0);
        block_steps_.push_back(0);
    }
    const Eigen::VectorXd pose_sum = frames.colwise().sum().transpose();
    Eigen::VectorXd step_sum = (frames.bottomRows(frames.rows() - 1) - frames.topRows(frames.rows() - 1))
                                   .cwiseAbs().colwise().sum().transpose();
    long steps = static_cast<long>(frames.rows()) - 1;
    if (frames_ > 0) {   // the step from the previous clip's last frame into this one
        step_sum += (frames.row(0).transpose() - last_frame_).cwiseAbs();
        ++steps;
    }
    float* sums = sums_.data() + static_cast<std::size_t>(block * 2 * d);
    for (Eigen::Index k = 0; k < d; ++k) {
        sums[k] += static_cast<float>(pose_sum[k]);
        sums[d + k] += static_cast<float>(step_sum[k]);
    }
    block_frames_[static_cast<std::size_t>(block)] += frames.rows();
    block_steps_[static_cast<std::size_t>(block)] += steps;
    for (Eigen::Index k = 0; k < d; ++k)
        axes_.push_back(basis.axes.cols() == 0 ? std::int8_t{0}
                                                : static_cast<std::int8_t>(std::lround(127.0 * std::clamp(basis.axes(k, 0), -1.0, 1.0))));
    last_frame_ = frames.row(frames.rows() - 1).transpose();
    frames_ += frames.rows();
    ++clips_;
}

long BehaviourSummariser::block_first_frame(long block) const { return block * clips_per_block_ * clip_length_ + 1; }

long BehaviourSummariser::block_last_frame(long block) const {
    return std::min(frames_, (block + 1) * clips_per_block_ * clip_length_);
}

SegmentSummary BehaviourSummariser::summarise(long first_frame, long last_frame, double fps, double trim_s) const {
    if (first_frame < 1 || last_frame < first_frame || last_frame > frames_)
        throw Error("behaviour summariser: expected frames within 1.." + std::to_string(frames_) + ", found " +
                    std::to_string(first_frame) + ".." + std::to_string(last_frame));
    const long blocks = static_cast<long>(block_frames_.size());
    const long trim = std::lround(std::max(0.0, trim_s) * fps);
    const auto blocks_within = [&](long lo, long hi) {
        std::vector<long> chosen;
        for (long b = 0; b < blocks; ++b)
            if (block_first_frame(b) >= lo && block_last_frame(b) <= hi) chosen.push_back(b);
        return chosen;
    };
    std::vector<long> chosen;
    if (last_frame - first_frame >= 2 * trim) chosen = blocks_within(first_frame + trim, last_frame - trim);
    if (chosen.empty()) chosen = blocks_within(first_frame, last_frame);
    if (chosen.empty())   // shorter than a block: every block it touches
        for (long b = 0; b < blocks; ++b)
            if (block_last_frame(b) >= first_frame && block_first_frame(b) <= last_frame) chosen.push_back(b);

    const Eigen::Index d = dimension_;
    Eigen::VectorXd pose = Eigen::VectorXd::Zero(d), motion = Eigen::VectorXd::Zero(d);
    long frames = 0, steps = 0;
    std::vector<long> moving_clips;
    for (long b : chosen) {
        const float* sums = sums_.data() + static_cast<std::size_t>(b * 2 * d);
        for (Eigen::Index k = 0; k < d; ++k) {
            pose[k] += sums[k];
            motion[k] += sums[d + k];
        }
        frames += block_frames_[static_cast<std::size_t>(b)];
        steps += block_steps_[static_cast<std::size_t>(b)];
        for (long c = b * clips_per_block_; c < std::min(clips_, (b + 1) * clips_per_block_); ++c) {
            const std::int8_t* axis = axes_.data() + static_cast<std::size_t>(c * d);
            if (std::any_of(axis, axis + d, [](std::int8_t v) { return v != 0; })) moving_clips.push_back(c);
        }
    }
    SegmentSummary s;
    s.pose.resize(static_cast<std::size_t>(d));
    s.motion.resize(static_cast<std::size_t>(d));
    for (Eigen::Index k = 0; k < d; ++k) {
        s.pose[static_cast<std::size_t>(k)] = static_cast<float>(pose[k] / static_cast<double>(frames));
        s.motion[static_cast<std::size_t>(k)] = steps > 0 ? static_cast<float>(motion[k] / static_cast<double>(steps)) : 0.0f;
    }
    s.subspace.assign(static_cast<std::size_t>(d * (d + 1) / 2 + 1), 0.0f);
    if (moving_clips.empty()) {
        s.subspace.back() = 1.0f;
        return s;
    }
    Eigen::MatrixXf axes(d, static_cast<Eigen::Index>(moving_clips.size()));
    for (std::size_t j = 0; j < moving_clips.size(); ++j)
        for (Eigen::Index k = 0; k < d; ++k)
            axes(k, static_cast<Eigen::Index>(j)) = axes_[static_cast<std::size_t>(moving_clips[j] * d + k)] / 127.0f;
    Eigen::MatrixXf projector = Eigen::MatrixXf::Zero(d, d);
    projector.selfadjointView<Eigen::Upper>().rankUpdate(axes);
    std::size_t at = 0;
    double norm2 = 0.0;
    for (Eigen::Index i = 0; i < d; ++i)
        for (Eigen::Index j = i; j < d; ++j) {
            const float v = projector(i, j) * (i == j ? 1.0f : kSqrt2);
            s.subspace[at++] = v;
            norm2 += static_cast<double>(v) * v;
        }
    const float scale = static_cast<float>(1.0 / std::sqrt(norm2));
    for (std::size_t i = 0; i + 1 < s.subspace.size(); ++i) s.subspace[i] *= scale;
    return s;
}

double within_dissimilarity(const SegmentSummary& a, const SegmentSummary& b, const BehaviourOptions& options) {
    const double na = std::sqrt(dot(a.motion, a.motion)), nb = std::sqrt(dot(b.motion, b.motion));
    // Two still segments move alike; a still and a moving one not at all.
    const double cosine = na == 0.0 || nb == 0.0 ? (na == nb ? 1.0 : 0.0) : dot(a.motion, b.motion) / (na * nb);
    double pose2 = 0.0;
    for (std::size_t k = 0; k < a.pose.size(); ++k) {
        const double diff = static_cast<double>(a.pose[k]) - b.pose[k];
        pose2 += diff * diff;
    }
    return std::max(0.0, 1.0 - cosine) / options.motion_scale + std::sqrt(pose2) / options.pose_scale;
}

double subspace_distance(const SegmentSummary& a, const SegmentSummary& b) {
    return std::clamp(1.0 - dot(a.subspace, b.subspace), 0.0, 1.0);
}

std::vector<std::vector<int>> group_summaries(const std::vector<std::vector<SegmentSummary>>& recordings,
                                               const BehaviourOptions& options) {
    check_fields(options);
    const SegmentSummary* first = nullptr;
    for (const auto& recording : recordings)
        if (!recording.empty()) {
            first = &recording.front();
            break;
        }
    std::vector<std::vector<int>> ids(recordings.size());
    if (first == nullptr) return ids;
    for (std::size_t r = 0; r < recordings.size(); ++r)
        for (std::size_t i = 0; i < recordings[r].size(); ++i) {
            require_size(recordings[r][i].pose, first->pose.size(), "pose", r, i);
            require_size(recordings[r][i].motion, first->pose.size(), "motion profile", r, i);
            require_size(recordings[r][i].subspace, first->subspace.size(), "subspace", r, i);
        }

    // Step 1, then the groups of step 2: per group its segment count and the sum of its segments'
    // unit subspaces (the mean cross distance of two groups is 1 - <sum_A, sum_B> / (n_A n_B)).
    std::vector<double> segments;
    std::vector<std::size_t> recording_of;   // each group's recording, before any merge
    std::vector<std::vector<std::size_t>> group_of(recordings.size());
    for (std::size_t r = 0; r < recordings.size(); ++r) {
        const std::vector<int> local = group_recording(recordings[r], options);
        const std::size_t offset = segments.size();
        for (const int g : local) {
            const std::size_t group = offset + static_cast<std::size_t>(g);
            if (group == segments.size()) {
                segments.push_back(0.0);
                recording_of.push_back(r);
            }
            segments[group] += 1.0;
            group_of[r].push_back(group);
        }
    }
    const std::size_t n = segments.size();
    const auto k = static_cast<Eigen::Index>(first->subspace.size());
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), k);
    for (std::size_t r = 0; r < recordings.size(); ++r)
        for (std::size_t i = 0; i < recordings[r].size(); ++i)
            sums.row(static_cast<Eigen::Index>(group_of[r][i])) +=
                Eigen::Map<const Eigen::VectorXf>(recordings[r][i].subspace.data(), k).cast<double>().transpose();
    // Every pair's product of subspace sums, and whether the pair shares a recording, kept up to date
    // as groups merge (a merged group's products are the sums of its parts'): a score is then a
    // look-up, not a dot product of d(d+1)/2 values. n groups take n(n-1)/2 x 9 bytes.
    std::vector<double> products(n < 2 ? 0 : n * (n - 1) / 2);
    std::vector<char> share(products.size());
    constexpr Eigen::Index block_rows = 256;   // products a block of rows at a time: never n x n at once
    for (Eigen::Index first_row = 0; first_row < sums.rows(); first_row += block_rows) {
        const Eigen::Index rows = std::min(block_rows, sums.rows() - first_row);
        const Eigen::MatrixXd block = sums.middleRows(first_row, rows) * sums.transpose();
        for (Eigen::Index row = 0; row < rows; ++row) {
            const auto a = static_cast<std::size_t>(first_row + row);
            for (std::size_t b = a + 1; b < n; ++b) {
                products[pair_index(n, a, b)] = block(row, static_cast<Eigen::Index>(b));
                share[pair_index(n, a, b)] = recording_of[a] == recording_of[b];
            }
        }
    }
    sums.resize(0, 0);
    const auto at = [n](std::size_t a, std::size_t b) { return a < b ? pair_index(n, a, b) : pair_index(n, b, a); };
    const double threshold = std::max(options.cross_threshold, std::numeric_limits<double>::min());
    const std::vector<int> group_ids = numbered(agglomerate(
        n,
        [&](std::size_t a, std::size_t b) {
            const std::size_t pair = pair_index(n, a, b);
            if (share[pair]) return kInfinity;
            return std::clamp(1.0 - products[pair] / (segments[a] * segments[b]), 0.0, 1.0) / threshold;
        },
        [&](std::size_t a, std::size_t b) {
            for (std::size_t z = 0; z < n; ++z) {
                if (z == a || z == b) continue;
                products[at(a, z)] += products[at(b, z)];
                share[at(a, z)] = share[at(a, z)] || share[at(b, z)];
            }
            segments[a] += segments[b];
        }));
    // Groups are in order of first appearance, so their numbering is the segments' one.
    for (std::size_t r = 0; r < recordings.size(); ++r)
        for (const std::size_t g : group_of[r]) ids[r].push_back(group_ids[g]);
    return ids;
}

}  // namespace mocapseg

namespace mocapseg {

void group_behaviours(const std::vector<Segmentation*>& batch, const BehaviourOptions& options) {
    std::vector<std::vector<SegmentSummary>> summaries;
    for (std::size_t r = 0; r < batch.size(); ++r) {
        if (batch[r]->summaries.size() != batch[r]->segments.size())
            throw Error("group_behaviours: expected one summary per segment, found " +
                        std::to_string(batch[r]->summaries.size()) + " summaries for " +
                        std::to_string(batch[r]->segments.size()) + " segments (recording " + std::to_string(r + 1) + ")");
        summaries.push_back(batch[r]->summaries);
    }
    const std::vector<std::vector<int>> ids = group_summaries(summaries, options);
    for (std::size_t r = 0; r < batch.size(); ++r)
        for (std::size_t i = 0; i < ids[r].size(); ++i) batch[r]->segments[i].behaviour = ids[r][i];
}

}  // namespace mocapseg
