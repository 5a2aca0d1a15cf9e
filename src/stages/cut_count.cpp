// SPDX-License-Identifier: MIT
#include "mocapseg/stages/cut_count.hpp"

#include "mocapseg/error.hpp"

#include <map>
#include <queue>
#include <set>
#include <string>
#include <utility>

namespace mocapseg {
namespace {

using Eigen::Index;

// Sum over rows [a, b) of the squared distance to their mean, in O(dimensions) from prefix sums.
class SegmentCost {
public:
    explicit SegmentCost(const Eigen::MatrixXd& x) : sums_(x.rows() + 1, x.cols()), squares_(x.rows() + 1) {
        sums_.row(0).setZero();
        squares_(0) = 0.0;
        for (Index i = 0; i < x.rows(); ++i) {
            sums_.row(i + 1) = sums_.row(i) + x.row(i);
            squares_(i + 1) = squares_(i) + x.row(i).squaredNorm();
        }
    }
    double operator()(Index a, Index b) const {
        return squares_(b) - squares_(a) - (sums_.row(b) - sums_.row(a)).squaredNorm() / static_cast<double>(b - a);
    }
    Eigen::RowVectorXd mean(Index a, Index b) const {
        return (sums_.row(b) - sums_.row(a)) / static_cast<double>(b - a);
    }

private:
    Eigen::MatrixXd sums_;
    Eigen::VectorXd squares_;
};

int nearest_label(const Eigen::MatrixXd& centres, const Eigen::RowVectorXd& point) {
    Index best = 0;
    (centres.rowwise() - point).rowwise().squaredNorm().minCoeff(&best);
    return static_cast<int>(best);
}

// Bottom-up: merge the neighbours whose union costs least until `count` runs are left.
std::vector<LabelRun> merge_to(const SegmentCost& cost, std::vector<LabelRun> runs, std::size_t count) {
    const std::size_t n = runs.size();
    std::vector<std::size_t> next(n), prev(n);
    for (std::size_t i = 0; i < n; ++i) next[i] = i + 1, prev[i] = i - 1;   // prev[0] wraps: never read
    const auto gain = [&](std::size_t i) {
        const LabelRun& a = runs[i];
        const LabelRun& b = runs[next[i]];
        return cost(a.first, b.first + b.size) - cost(a.first, a.first + a.size) - cost(b.first, b.first + b.size);
    };
    std::set<std::pair<double, std::size_t>> merges;   // (added cost, left run): the earliest on a tie
    std::vector<double> gains(n);
    for (std::size_t i = 0; i + 1 < n; ++i) merges.insert({gains[i] = gain(i), i});
    for (std::size_t left = n; left > count; --left) {
        const std::size_t i = merges.begin()->second;
        const std::size_t j = next[i];
        merges.erase(merges.begin());
        if (next[j] < n) merges.erase({gains[j], j});
        if (i > 0) merges.erase({gains[prev[i]], prev[i]});
        if (runs[j].size > runs[i].size) runs[i].label = runs[j].label;
        runs[i].size += runs[j].size;
        next[i] = next[j];
        if (next[i] < n) prev[next[i]] = i, merges.insert({gains[i] = gain(i), i});
        if (i > 0) merges.insert({gains[prev[i]] = gain(prev[i]), prev[i]});
    }
    std::vector<LabelRun> kept;
    for (std::size_t i = 0; i < n; i = next[i]) kept.push_back(runs[i]);
    return kept;
}

struct Split {
    double gain = 0.0;   // how much the cost falls
    Index first = 0, size = 0, at = 0;
    bool operator<(const Split& o) const { return gain != o.gain ? gain < o.gain : first > o.first; }
};

// Top-down: split where one cut lowers the cost most until `count` runs, pieces >= min_length if possible.
std::vector<LabelRun> split_to(const SegmentCost& cost, const Eigen::MatrixXd& centres, std::vector<LabelRun> runs,
                               std::size_t count, Index min_length) {
    std::map<Index, LabelRun> current;
    for (const LabelRun& run : runs) current[run.first] = run;
    std::priority_queue<Split> splits;
    Index shortest = min_length;
    const auto consider = [&](const LabelRun& run) {
        const Index a = run.first, b = run.first + run.size;
        if (run.size < 2 * shortest) return;
        Split best{-1.0, a, run.size, a};
        for (Index t = a + shortest; t <= b - shortest; ++t) {
            const double g = cost(a, b) - cost(a, t) - cost(t, b);
            if (g > best.gain) best.gain = g, best.at = t;
        }
        splits.push(best);
    };
    for (const LabelRun& run : runs) consider(run);
    while (current.size() < count) {
        if (splits.empty()) {   // no piece of min_length fits any more: allow single clips
            shortest = 1;
            for (const auto& entry : current) consider(entry.second);
        }
        const Split s = splits.top();
        splits.pop();
        const auto found = current.find(s.first);
        if (found == current.end() || found->second.size != s.size) continue;   // split since
        const LabelRun left{s.first, s.at - s.first, nearest_label(centres, cost.mean(s.first, s.at))};
        const LabelRun right{s.at, s.first + s.size - s.at, nearest_label(centres, cost.mean(s.at, s.first + s.size))};
        current[left.first] = left;
        current[right.first] = right;
        consider(left);
        consider(right);
    }
    std::vector<LabelRun> out;
    for (const auto& entry : current) out.push_back(entry.second);
    return out;
}

}  // namespace

std::vector<LabelRun> with_cut_count(const Eigen::MatrixXd& embedding, std::vector<LabelRun> runs,
                                     const Eigen::MatrixXd& centres, long cuts, int min_length) {
    const Index rows = embedding.rows();
    if (cuts < 0 || cuts >= rows)
        throw Error("cannot place " + std::to_string(cuts) + " cuts in " + std::to_string(rows) +
                    " clips: from 0 to " + std::to_string(rows - 1) + " cuts fit");
    if (centres.rows() < 1 || centres.cols() != embedding.cols())
        throw Error("cut count: centres must have the embedding's " + std::to_string(embedding.cols()) + " columns");
    const SegmentCost cost(embedding);
    const auto count = static_cast<std::size_t>(cuts) + 1;
    if (runs.size() > count) return merge_to(cost, std::move(runs), count);
    if (runs.size() < count) return split_to(cost, centres, std::move(runs), count, std::max(min_length, 1));
    return runs;
}

}  // namespace mocapseg
