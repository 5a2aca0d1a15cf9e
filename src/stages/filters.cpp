// SPDX-License-Identifier: MIT
#include "mocapseg/stages/filters.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <cstddef>
#include <set>
#include <string>
#include <tuple>
#include <utility>

namespace mocapseg {
namespace {

using Eigen::Index;

void require_odd_window(const char* filter, int window, int smallest) {
    if (window < smallest || window % 2 == 0)
        throw Error(std::string(filter) + " window must be odd and >= " + std::to_string(smallest) + ", found " +
                    std::to_string(window));
}

// First and last clip of the window of `window` clips centred on `centre`, clipped at the ends.
std::pair<Index, Index> window_bounds(Index centre, int window, Index size) {
    const Index half = window / 2;
    return {std::max<Index>(0, centre - half), std::min<Index>(size - 1, centre + half)};
}

int label_at(const std::vector<int>& labels, Index i) { return labels[static_cast<std::size_t>(i)]; }

// One position of the adaptive median filter: grow the window until its median is not an extreme.
int adaptive_median_at(const std::vector<int>& labels, Index position, int max_window) {
    const int value = label_at(labels, position);
    std::vector<int> window;
    int median = value;
    for (int size = 3; size <= max_window; size += 2) {
        const auto [first, last] = window_bounds(position, size, static_cast<Index>(labels.size()));
        window.assign(labels.begin() + first, labels.begin() + last + 1);
        std::sort(window.begin(), window.end());
        const int lowest = window.front();
        const int highest = window.back();
        median = window[(window.size() - 1) / 2];  // the lower median when the clipped window is even
        if (lowest < median && median < highest) return lowest < value && value < highest ? value : median;
    }
    return median;
}

// How often each label occurs in labels[first..last], sorted by label.
std::vector<std::pair<int, Index>> label_counts(const std::vector<int>& labels, Index first, Index last) {
    std::vector<int> window(labels.begin() + first, labels.begin() + last + 1);
    std::sort(window.begin(), window.end());
    std::vector<std::pair<int, Index>> counts;
    for (const int label : window) {
        if (counts.empty() || counts.back().first != label) counts.emplace_back(label, 0);
        ++counts.back().second;
    }
    return counts;
}

// `label` must occur in the window that `counts` describes.
Index count_of(const std::vector<std::pair<int, Index>>& counts, int label) {
    return std::lower_bound(counts.begin(), counts.end(), label,
                            [](const std::pair<int, Index>& entry, int value) { return entry.first < value; })
        ->second;
}

int mode_at(const std::vector<int>& labels, Index position, int window) {
    const auto [first, last] = window_bounds(position, window, static_cast<Index>(labels.size()));
    const std::vector<std::pair<int, Index>> counts = label_counts(labels, first, last);
    Index most = 0;
    for (const auto& entry : counts) most = std::max(most, entry.second);
    const int value = label_at(labels, position);
    if (count_of(counts, value) == most) return value;
    // Nearest most frequent label; at equal distance the earlier clip.
    for (Index distance = 1;; ++distance) {
        for (const Index i : {position - distance, position + distance})
            if (i >= first && i <= last && count_of(counts, label_at(labels, i)) == most) return label_at(labels, i);
    }
}

// The runs of merge_short_segments as a doubly linked list, with the short ones in an ordered set.
class RunMerger {
public:
    RunMerger(std::vector<LabelRun> runs, int min_length)
        : runs_(std::move(runs)), min_length_(min_length), alive_(runs_.size(), true), remaining_(runs_.size()) {
        for (std::size_t k = 0; k < runs_.size(); ++k) {
            previous_.push_back(static_cast<std::ptrdiff_t>(k) - 1);
            next_.push_back(k + 1 < runs_.size() ? static_cast<std::ptrdiff_t>(k) + 1 : -1);
            enqueue(k);
        }
    }

    void merge_all() {
        while (!short_runs_.empty() && remaining_ > 1) {
            const auto shortest = static_cast<std::ptrdiff_t>(std::get<2>(*short_runs_.begin()));
            const std::ptrdiff_t left = previous_[static_cast<std::size_t>(shortest)];
            const std::ptrdiff_t right = next_[static_cast<std::size_t>(shortest)];
            const bool into_left = right < 0 || (left >= 0 && run(left).size <= run(right).size);
            const std::ptrdiff_t target = into_left ? left : right;
            const std::ptrdiff_t beyond = into_left ? right : left;
            absorb(target, shortest);
            if (beyond >= 0 && run(beyond).label == run(target).label) absorb(target, beyond);
        }
    }

    std::vector<int> labels(std::size_t size) const {
        std::vector<int> result(size);
        for (std::size_t k = 0; k < runs_.size(); ++k)
            if (alive_[k])
                std::fill_n(result.begin() + runs_[k].first, runs_[k].size, runs_[k].label);
        return result;
    }

private:
    using Key = std::tuple<Index, Index, std::size_t>;  // size, first clip, run: shortest, then earliest

    LabelRun& run(std::ptrdiff_t k) { return runs_[static_cast<std::size_t>(k)]; }
    Key key(std::size_t k) const { return {runs_[k].size, runs_[k].first, k}; }

    void enqueue(std::size_t k) {
        if (runs_[k].size < min_length_) short_runs_.insert(key(k));
    }

    // Run `target` takes over its neighbour `k`, keeping its own label.
    void absorb(std::ptrdiff_t target, std::ptrdiff_t k) {
        const auto t = static_cast<std::size_t>(target);
        const auto gone = static_cast<std::size_t>(k);
        short_runs_.erase(key(t));
        short_runs_.erase(key(gone));
        runs_[t].first = std::min(runs_[t].first, runs_[gone].first);
        runs_[t].size += runs_[gone].size;
        const std::ptrdiff_t before = previous_[gone];
        const std::ptrdiff_t after = next_[gone];
        if (before >= 0) next_[static_cast<std::size_t>(before)] = after;
        if (after >= 0) previous_[static_cast<std::size_t>(after)] = before;
        alive_[gone] = false;
        --remaining_;
        enqueue(t);
    }

    std::vector<LabelRun> runs_;
    Index min_length_;
    std::vector<bool> alive_;
    std::size_t remaining_;
    std::vector<std::ptrdiff_t> previous_;
    std::vector<std::ptrdiff_t> next_;
    std::set<Key> short_runs_;
};

}  // namespace

std::vector<int> adaptive_median_filter(const std::vector<int>& labels, int max_window) {
    require_odd_window("adaptive median filter", max_window, 3);
    std::vector<int> result(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i)
        result[i] = adaptive_median_at(labels, static_cast<Index>(i), max_window);
    return result;
}

std::vector<int> mode_filter(const std::vector<int>& labels, int window) {
    require_odd_window("mode filter", window, 1);
    std::vector<int> result(labels.size());
    for (std::size_t i = 0; i < labels.size(); ++i) result[i] = mode_at(labels, static_cast<Index>(i), window);
    return result;
}

std::vector<int> merge_short_segments(const std::vector<int>& labels, int min_length) {
    if (min_length < 1)
        throw Error("merge_short_segments min_length must be >= 1, found " + std::to_string(min_length));
    RunMerger merger(label_runs(labels), min_length);
    merger.merge_all();
    return merger.labels(labels.size());
}

}  // namespace mocapseg
