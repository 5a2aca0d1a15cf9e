// SPDX-License-Identifier: MIT
#include "mocapseg/stages/similarity_band.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/stages/similarity.hpp"

#include <algorithm>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

namespace mocapseg {

BandBuilder::BandBuilder(int width, bool compact, bool fit_to_clips)
    : compact_(compact), limit_(width), fit_to_clips_(fit_to_clips) {
    if (width < 1) throw Error("similarity band width must be >= 1, found " + std::to_string(width));
    band_.width = fit_to_clips ? std::min(width, kFirstWidth) : width;
}

void BandBuilder::reserve(Eigen::Index clips) {
    // Clips further apart than the recording is long have no similarity to hold: the width is set
    // to what `clips` can use, so memory follows the recording, not sigma.
    const auto usable = static_cast<int>(std::min<Eigen::Index>(limit_, std::max<Eigen::Index>(clips - 1, 1)));
    if (fit_to_clips_ && usable > band_.width) relayout(usable);
    const auto values = static_cast<std::size_t>(std::max<Eigen::Index>(clips, 0)) * static_cast<std::size_t>(band_.width);
    // Only a hint, and often a generous upper bound: if it cannot be had, the band grows as clips come.
    try {
        if (compact_)
            band_.compact_values.reserve(values);
        else
            band_.values.reserve(values);
    } catch (const std::bad_alloc&) {
    } catch (const std::length_error&) {
    }
}

// Lays the band out again `width` wide, keeping every stored similarity that fits.
void BandBuilder::relayout(int width) {
    const auto move = [&](auto& values) {
        using Value = typename std::decay_t<decltype(values)>::value_type;
        std::decay_t<decltype(values)> wider(static_cast<std::size_t>(band_.clips) * static_cast<std::size_t>(width), Value{0});
        const int kept = std::min(width, band_.width);
        for (Eigen::Index i = 0; i < band_.clips; ++i)
            std::copy_n(values.begin() + i * band_.width, kept, wider.begin() + i * width);
        values.swap(wider);
    };
    if (compact_)
        move(band_.compact_values);
    else
        move(band_.values);
    band_.width = width;
}

void BandBuilder::push(ClipBasis basis) {
    const Eigen::Index j = band_.clips;
    // Clip j has min(limit, j) neighbours before it in the band; the width doubles to make room, so
    // that a band wider than the recording is never allocated.
    const int needed = static_cast<int>(std::min<Eigen::Index>(limit_, j));
    if (needed > band_.width) relayout(std::min(limit_, std::max(needed, 2 * band_.width)));
    // Row j is added (its entries come with later clips); window_ holds the bases of clips
    // j - window_.size() .. j - 1, whose entries for clip j are set now.
    const auto fill = [&](auto& values) {
        using Value = typename std::decay_t<decltype(values)>::value_type;
        values.resize(values.size() + static_cast<std::size_t>(band_.width), Value{0});
        const Eigen::Index first = j - static_cast<Eigen::Index>(window_.size());
        for (std::size_t k = 0; k < window_.size(); ++k) {
            const Eigen::Index i = first + static_cast<Eigen::Index>(k);
            values[static_cast<std::size_t>(i * band_.width + (j - i - 1))] = static_cast<Value>(clip_similarity(window_[k], basis));
        }
    };
    if (compact_)
        fill(band_.compact_values);
    else
        fill(band_.values);
    window_.push_back(std::move(basis));
    if (window_.size() > static_cast<std::size_t>(limit_)) window_.pop_front();
    ++band_.clips;
}

// Leaves the builder empty (same width limit), ready for another sequence.
SimilarityBand BandBuilder::finish() {
    const auto usable = static_cast<int>(std::min<Eigen::Index>(limit_, std::max<Eigen::Index>(band_.clips - 1, 1)));
    if (fit_to_clips_ && usable != band_.width) relayout(usable);
    SimilarityBand band = std::move(band_);
    band_ = SimilarityBand{};
    band_.width = fit_to_clips_ ? std::min(limit_, kFirstWidth) : limit_;
    window_.clear();
    return band;
}

}  // namespace mocapseg
