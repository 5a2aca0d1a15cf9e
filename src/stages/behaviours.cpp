// SPDX-License-Identifier: MIT
#include "mocapseg/stages/behaviours.hpp"

#include "detail/behaviour_grouping.hpp"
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

// Step 1 on `n` consecutive segments of one recording: exact average linkage on within_dissimilarity,
// with every pair's dissimilarity in a table (n(n-1)/2 floats: 8 MB at GroupingLimits' 2,048).
std::vector<int> group_window(const SegmentSummary* segments, std::size_t n, const BehaviourOptions& options) {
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

// A cluster while groups merge: its segments (indices into the batch, ascending) and the sources they
// come from (recordings, or windows of one recording), ascending; clusters that share a source never
// merge, because an exact grouping already kept their parts apart.
struct Group {
    std::vector<std::size_t> members;
    std::vector<std::size_t> sources;
};

bool share_a_source(const Group& a, const Group& b) {
    for (auto x = a.sources.begin(), y = b.sources.begin(); x != a.sources.end() && y != b.sources.end();) {
        if (*x == *y) return true;
        *x < *y ? ++x : ++y;
    }
    return false;
}

// Exact average linkage over the n groups at `groups`, merging only groups that share no source.
// `fill_sums(sums)` sets, per pair (packed upper triangle), the sum of the linkage's term over the two
// groups' member pairs; `score(sum, size_a, size_b)` normalises a sum so that at most 1 merges. A
// merged group's sums are the sums of its parts', so member pairs are never revisited. n(n-1)/2 x 9
// bytes: 19 MB at GroupingLimits' 2,048. Returns per group the slot of its cluster (its lowest group).
template <class FillSums, class Score>
std::vector<std::size_t> agglomerate_groups(const Group* groups, std::size_t n, FillSums fill_sums, Score score) {
    std::vector<double> sums(n < 2 ? 0 : n * (n - 1) / 2);
    fill_sums(sums);
    std::vector<char> share(sums.size());
    for (std::size_t a = 0; a < n; ++a)
        for (std::size_t b = a + 1; b < n; ++b) share[pair_index(n, a, b)] = share_a_source(groups[a], groups[b]);
    std::vector<double> size(n);
    for (std::size_t i = 0; i < n; ++i) size[i] = static_cast<double>(groups[i].members.size());
    const auto at = [n](std::size_t a, std::size_t b) { return a < b ? pair_index(n, a, b) : pair_index(n, b, a); };
    return agglomerate(
        n,
        [&](std::size_t a, std::size_t b) {
            const std::size_t pair = pair_index(n, a, b);
            return share[pair] ? kInfinity : score(sums[pair], size[a], size[b]);
        },
        [&](std::size_t a, std::size_t b) {
            for (std::size_t z = 0; z < n; ++z) {
                if (z == a || z == b) continue;
                sums[at(a, z)] += sums[at(b, z)];
                share[at(a, z)] = share[at(a, z)] || share[at(b, z)];
            }
            size[a] += size[b];
        });
}

// Rounds beyond which reduce_in_chunks() stops even if rounds still merge: bounds its time at
// kMaxRounds x (groups x chunk) linkage terms.
constexpr int kMaxRounds = 16;

// Groups (in order of first appearance) reduced by rounds of agglomerate_chunk(first group, count), each
// on the clusters of the one before: one round over all of them once they are at most `exact` (exact
// average linkage over what is left, and the last round), else over consecutive chunks of at most
// `chunk`. Chunked rounds take four arrangements in turn: sorted by `key(group)` (a coarse label of
// what the group does, so that alike groups anywhere in the batch meet in one chunk) or in order of
// first appearance, each with chunk boundaries as they fall and then moved by half a chunk (so that
// neighbours across a boundary meet). Ends after the round over all, after four chunked rounds in a
// row (every arrangement) that merged nothing, or after kMaxRounds. Returns the clusters, in order of
// first appearance.
template <class AgglomerateChunk, class Key>
std::vector<Group> reduce_in_chunks(std::vector<Group> groups, std::size_t exact, std::size_t chunk,
                                    AgglomerateChunk agglomerate_chunk, Key key) {
    exact = std::max<std::size_t>(exact, 2);
    chunk = std::clamp<std::size_t>(chunk, 2, exact);
    const auto first_appearance = [](const Group& a, const Group& b) { return a.members.front() < b.members.front(); };
    int idle_rounds = 0;
    for (int round = 0;; ++round) {
        const std::size_t n = groups.size();
        const bool all = n <= exact, sorted = !all && round % 2 == 0;
        if (sorted) {
            std::vector<std::size_t> keys;
            for (const Group& group : groups) keys.push_back(key(group));
            std::vector<std::size_t> order(n);
            for (std::size_t i = 0; i < n; ++i) order[i] = i;
            std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
            std::vector<Group> by_key;
            for (const std::size_t i : order) by_key.push_back(std::move(groups[i]));
            groups = std::move(by_key);
        }
        std::vector<std::size_t> bounds{0};
        if (!all) {
            const std::size_t chunks = (n + chunk - 1) / chunk;
            const std::size_t size = (n + chunks - 1) / chunks;   // balanced, each at most `chunk`
            for (std::size_t at = round % 4 >= 2 ? std::max<std::size_t>(size / 2, 1) : size; at < n; at += size)
                bounds.push_back(at);
        }
        bounds.push_back(n);
        std::vector<Group> next;
        for (std::size_t c = 0; c + 1 < bounds.size(); ++c) {
            const std::size_t first = bounds[c], count = bounds[c + 1] - first;
            const std::vector<std::size_t> slot = agglomerate_chunk(groups.data() + first, count);
            // A cluster's slot is its lowest group in the chunk, which comes first.
            std::vector<std::size_t> merged_into(count);
            for (std::size_t i = 0; i < count; ++i) {
                Group& group = groups[first + i];
                if (slot[i] == i) {
                    merged_into[i] = next.size();
                    next.push_back(std::move(group));
                    continue;
                }
                Group& into = next[merged_into[slot[i]]];
                for (const auto list : {&Group::members, &Group::sources}) {   // sources never repeat: sharers do not merge
                    std::vector<std::size_t>& target = into.*list;
                    const std::size_t middle = target.size();
                    target.insert(target.end(), (group.*list).begin(), (group.*list).end());
                    std::inplace_merge(target.begin(), target.begin() + static_cast<std::ptrdiff_t>(middle), target.end());
                }
            }
        }
        if (sorted) std::sort(next.begin(), next.end(), first_appearance);
        if (all) return next;
        idle_rounds = next.size() == n ? idle_rounds + 1 : 0;
        groups = std::move(next);
        if (idle_rounds == 4 || round + 1 == kMaxRounds) return groups;
    }
}

// The coordinate in which the sum of `values(segment)` over a group's members is largest: alike
// groups have nearly equal means, so nearly always the same one.
template <class Values>
std::size_t largest_coordinate(const Group& group, Values values) {
    std::vector<double> sum;
    for (const std::size_t s : group.members) {
        const std::vector<float>& v = values(s);
        sum.resize(v.size(), 0.0);
        for (std::size_t k = 0; k < v.size(); ++k) sum[k] += v[k];
    }
    return static_cast<std::size_t>(std::max_element(sum.begin(), sum.end()) - sum.begin());
}

// Per segment of the batch, the number of its cluster by first appearance (clusters are in that order).
std::vector<int> cluster_numbers(const std::vector<Group>& clusters, std::size_t segments) {
    std::vector<int> number(segments);
    for (std::size_t c = 0; c < clusters.size(); ++c)
        for (const std::size_t s : clusters[c].members) number[s] = static_cast<int>(c);
    return number;
}

// A group's mean summary for within_dissimilarity beyond one window: its members' mean pose and the
// mean of their unit motion profiles (zero, i.e. still, only if every member holds still).
SegmentSummary mean_summary(const SegmentSummary* segments, const Group& group) {
    const std::size_t d = segments[group.members.front()].pose.size();
    std::vector<double> pose(d, 0.0), motion(d, 0.0);
    for (const std::size_t s : group.members) {
        const SegmentSummary& segment = segments[s];
        double norm2 = 0.0;
        for (const float v : segment.motion) norm2 += static_cast<double>(v) * v;
        const double scale = norm2 > 0.0 ? 1.0 / std::sqrt(norm2) : 0.0;
        for (std::size_t k = 0; k < d; ++k) {
            pose[k] += segment.pose[k];
            motion[k] += scale * segment.motion[k];
        }
    }
    SegmentSummary mean;
    const double count = static_cast<double>(group.members.size());
    for (std::size_t k = 0; k < d; ++k) {
        mean.pose.push_back(static_cast<float>(pose[k] / count));
        mean.motion.push_back(static_cast<float>(motion[k] / count));
    }
    return mean;
}

// Step 1: one recording's segments. Up to limits.exact_segments, exact average linkage; beyond, the
// recording is grouped as a batch of windows of consecutive segments would be: each window exactly,
// then the windows' groups by average linkage on their mean summaries, never two groups of one window.
std::vector<int> group_recording(const std::vector<SegmentSummary>& segments, const BehaviourOptions& options,
                                 const detail::GroupingLimits& limits) {
    const std::size_t n = segments.size(), window = std::max<std::size_t>(limits.exact_segments, 2);
    if (n <= window) return group_window(segments.data(), n, options);
    const std::size_t windows = (n + window - 1) / window, size = (n + windows - 1) / windows;
    std::vector<Group> groups;
    for (std::size_t w = 0; w < windows; ++w) {
        const std::size_t first = w * size, count = std::min(size, n - first), offset = groups.size();
        const std::vector<int> local = group_window(segments.data() + first, count, options);
        for (std::size_t i = 0; i < count; ++i) {
            const std::size_t g = offset + static_cast<std::size_t>(local[i]);
            if (g == groups.size()) groups.push_back({{}, {w}});
            groups[g].members.push_back(first + i);
        }
    }
    groups = reduce_in_chunks(std::move(groups), limits.exact_groups, limits.chunk_groups, [&](const Group* chunk, std::size_t m) {
        std::vector<SegmentSummary> means;
        for (std::size_t g = 0; g < m; ++g) means.push_back(mean_summary(segments.data(), chunk[g]));
        return agglomerate_groups(
            chunk, m,
            [&](std::vector<double>& sums) {
                for (std::size_t a = 0; a < m; ++a)
                    for (std::size_t b = a + 1; b < m; ++b)
                        sums[pair_index(m, a, b)] = static_cast<double>(chunk[a].members.size() * chunk[b].members.size()) *
                                                    within_dissimilarity(means[a], means[b], options);
            },
            [](double sum, double size_a, double size_b) { return sum / (size_a * size_b); });
    }, [&](const Group& group) {
        return largest_coordinate(group, [&](std::size_t s) -> const std::vector<float>& { return segments[s].motion; });
    });
    return cluster_numbers(groups, n);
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

namespace detail {

std::vector<std::vector<int>> group_summaries(const std::vector<const std::vector<SegmentSummary>*>& recordings,
                                               const BehaviourOptions& options, const GroupingLimits& limits) {
    check_fields(options);
    const SegmentSummary* first = nullptr;
    for (const auto* recording : recordings)
        if (!recording->empty()) {
            first = &recording->front();
            break;
        }
    std::vector<std::vector<int>> ids(recordings.size());
    if (first == nullptr) return ids;
    std::vector<const SegmentSummary*> segment;   // the batch's segments, recording by recording
    for (std::size_t r = 0; r < recordings.size(); ++r)
        for (std::size_t i = 0; i < recordings[r]->size(); ++i) {
            const SegmentSummary& s = (*recordings[r])[i];
            require_size(s.pose, first->pose.size(), "pose", r, i);
            require_size(s.motion, first->pose.size(), "motion profile", r, i);
            require_size(s.subspace, first->subspace.size(), "subspace", r, i);
            segment.push_back(&s);
        }

    // Step 1: each recording's groups, a source each.
    std::vector<Group> groups;
    for (std::size_t r = 0, offset = 0; r < recordings.size(); offset += recordings[r]->size(), ++r) {
        const std::vector<int> local = group_recording(*recordings[r], options, limits);
        const std::size_t base = groups.size();
        for (std::size_t i = 0; i < local.size(); ++i) {
            const std::size_t g = base + static_cast<std::size_t>(local[i]);
            if (g == groups.size()) groups.push_back({{}, {r}});
            groups[g].members.push_back(offset + i);
        }
    }
    // Step 2. With unit subspaces the mean subspace distance of two groups' segment pairs is
    // 1 - <sum_A, sum_B> / (n_A n_B): a group is its sum, so a merge adds sums and products, and
    // chunks of groups reduce as exactly as the whole batch would within each chunk.
    const auto k = static_cast<Eigen::Index>(first->subspace.size());
    const double threshold = std::max(options.cross_threshold, std::numeric_limits<double>::min());
    groups = reduce_in_chunks(std::move(groups), limits.exact_groups, limits.chunk_groups, [&](const Group* chunk, std::size_t n) {
        return agglomerate_groups(
            chunk, n,
            [&](std::vector<double>& products) {
                Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), k);
                for (std::size_t g = 0; g < n; ++g)
                    for (const std::size_t s : chunk[g].members)
                        sums.row(static_cast<Eigen::Index>(g)) +=
                            Eigen::Map<const Eigen::VectorXf>(segment[s]->subspace.data(), k).cast<double>().transpose();
                // A block of rows at a time against the rows from its first on: the upper triangle only,
                // never n x n at once.
                constexpr Eigen::Index block_rows = 256;
                for (Eigen::Index first_row = 0; first_row < sums.rows(); first_row += block_rows) {
                    const Eigen::Index rows = std::min(block_rows, sums.rows() - first_row);
                    const Eigen::MatrixXd block = sums.middleRows(first_row, rows) * sums.bottomRows(sums.rows() - first_row).transpose();
                    for (Eigen::Index row = 0; row < rows; ++row) {
                        const auto a = static_cast<std::size_t>(first_row + row);
                        for (std::size_t b = a + 1; b < n; ++b)
                            products[pair_index(n, a, b)] = block(row, static_cast<Eigen::Index>(b) - first_row);
                    }
                }
            },
            [&](double product, double size_a, double size_b) {
                return std::clamp(1.0 - product / (size_a * size_b), 0.0, 1.0) / threshold;
            });
    }, [&](const Group& group) {
        return largest_coordinate(group, [&](std::size_t s) -> const std::vector<float>& { return segment[s]->subspace; });
    });
    const std::vector<int> number = cluster_numbers(groups, segment.size());
    for (std::size_t r = 0, s = 0; r < recordings.size(); ++r)
        for (std::size_t i = 0; i < recordings[r]->size(); ++i) ids[r].push_back(number[s++]);
    return ids;
}

}  // namespace detail

std::vector<std::vector<int>> group_summaries(const std::vector<std::vector<SegmentSummary>>& recordings,
                                               const BehaviourOptions& options) {
    std::vector<const std::vector<SegmentSummary>*> pointers;
    for (const auto& recording : recordings) pointers.push_back(&recording);
    return detail::group_summaries(pointers, options, {});
}

}  // namespace mocapseg

namespace mocapseg {

void group_behaviours(const std::vector<Segmentation*>& batch, const BehaviourOptions& options) {
    std::vector<const std::vector<SegmentSummary>*> summaries;
    for (std::size_t r = 0; r < batch.size(); ++r) {
        if (batch[r]->summaries.size() != batch[r]->segments.size())
            throw Error("group_behaviours: expected one summary per segment, found " +
                        std::to_string(batch[r]->summaries.size()) + " summaries for " +
                        std::to_string(batch[r]->segments.size()) + " segments (recording " + std::to_string(r + 1) + ")");
        summaries.push_back(&batch[r]->summaries);   // not copied: an archive's summaries are large
    }
    const std::vector<std::vector<int>> ids = detail::group_summaries(summaries, options, {});
    for (std::size_t r = 0; r < batch.size(); ++r)
        for (std::size_t i = 0; i < ids[r].size(); ++i) batch[r]->segments[i].behaviour = ids[r][i];
}

}  // namespace mocapseg
