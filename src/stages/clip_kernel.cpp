// SPDX-License-Identifier: MIT
#include "mocapseg/stages/clip_kernel.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace mocapseg {

void ClipMeans::reserve(Eigen::Index clips) {
    sums_.reserve(static_cast<std::size_t>(clips * dimension_));
    squares_.reserve(static_cast<std::size_t>(clips));
    frames_.reserve(static_cast<std::size_t>(clips));
}

void ClipMeans::push(const Eigen::Ref<const Eigen::MatrixXd>& frames) {
    if (frames.cols() != dimension_)
        throw Error("clip means: expected " + std::to_string(dimension_) + " features per frame, found " +
                    std::to_string(frames.cols()));
    const Eigen::RowVectorXd sum = frames.colwise().sum();
    for (int c = 0; c < dimension_; ++c) sums_.push_back(static_cast<float>(sum[c]));
    squares_.push_back(static_cast<float>(frames.squaredNorm()));
    frames_.push_back(static_cast<int>(frames.rows()));
}

double KernelBand::block_sum(Eigen::Index first, Eigen::Index last) const {
    double off = 0.0;   // pairs i < j, counted once
    for (Eigen::Index i = first; i + 1 < last; ++i) off += row(i, last - 1 - i);
    return static_cast<double>(last - first) + 2.0 * off;
}

double KernelBand::cross_sum(Eigen::Index first, Eigen::Index middle, Eigen::Index last) const {
    return between_sum(first, middle, middle, last);
}

double KernelBand::between_sum(Eigen::Index a, Eigen::Index b, Eigen::Index c, Eigen::Index d) const {
    double sum = 0.0;
    for (Eigen::Index i = a; i < b; ++i) sum += row(i, d - 1 - i) - row(i, c - 1 - i);
    return sum;
}

double discrepancy(const KernelBand& kernel, Eigen::Index a, Eigen::Index b, Eigen::Index c, Eigen::Index d) {
    const auto n1 = static_cast<double>(b - a);
    const auto n2 = static_cast<double>(d - c);
    const double value = kernel.block_sum(a, b) / (n1 * n1) + kernel.block_sum(c, d) / (n2 * n2) -
                         2.0 * kernel.between_sum(a, b, c, d) / (n1 * n2);
    return std::max(0.0, value);   // a float rounding below 0 is a perfect match
}

KernelBand clip_kernel(SimilarityBand similarity, const ClipMeans& means, int pose_window_clips, const KernelOptions& options) {
    const Eigen::Index n = similarity.clips;
    const int width = similarity.width;
    if (means.clips() != n)
        throw Error("clip kernel: " + std::to_string(n) + " clips of similarity but " + std::to_string(means.clips()) +
                    " clips of feature sums");
    if (pose_window_clips < 1) throw Error("clip kernel: the pose window must hold at least one clip");
    const int dim = means.dimension();

    // Mean pose of each clip over the centred window, frame-weighted, from running sums, and the
    // chance part of its squared distance to another mean: its frames' variance over their number.
    using RowMajor = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
    RowMajor pose(n, dim);
    Eigen::VectorXf chance(n);
    const Eigen::Index half = pose_window_clips / 2;
    Eigen::VectorXd window = Eigen::VectorXd::Zero(dim);
    double window_squares = 0.0;
    long window_frames = 0;
    Eigen::Index in = 0, out = 0;   // the window holds clips [out, in)
    for (Eigen::Index i = 0; i < n; ++i) {
        for (; in < std::min(n, i + half + 1); ++in) {
            for (int c = 0; c < dim; ++c) window[c] += means.sum(in)[c];
            window_squares += means.squares(in);
            window_frames += means.frames(in);
        }
        for (; out < i - half; ++out) {
            for (int c = 0; c < dim; ++c) window[c] -= means.sum(out)[c];
            window_squares -= means.squares(out);
            window_frames -= means.frames(out);
        }
        const double frames = static_cast<double>(std::max(1L, window_frames));
        const Eigen::VectorXd mean = window / frames;
        pose.row(i) = mean.cast<float>().transpose();
        chance[i] = static_cast<float>(std::max(0.0, window_squares / frames - mean.squaredNorm()) / frames);
    }
    const Eigen::VectorXf norms = pose.rowwise().squaredNorm();

    // The similarity's float array becomes the kernel's prefix sums, row by row.
    KernelBand k;
    k.width = width;
    k.clips = n;
    k.prefix = std::move(similarity.compact_values);
    if (k.prefix.empty()) k.prefix.assign(similarity.values.begin(), similarity.values.end());
    std::vector<double>().swap(similarity.values);
    const double w = options.pose_weight;
    const double inv_h = 1.0 / options.pose_bandwidth;
    for (Eigen::Index i = 0; i < n; ++i) {
        float* row = &k.prefix[static_cast<std::size_t>(i * width)];
        const Eigen::Index reach = std::min<Eigen::Index>(width, n - 1 - i);
        double running = 0.0;
        for (Eigen::Index d = 1; d <= reach; ++d) {
            const double dist =
                std::max(0.0f, norms[i] + norms[i + d] - 2.0f * pose.row(i).dot(pose.row(i + d)) - chance[i] - chance[i + d]);
            running += (row[d - 1] + w * std::exp(-dist * inv_h)) / (1.0 + w);
            row[d - 1] = static_cast<float>(running);
        }
        for (Eigen::Index d = reach + 1; d <= width; ++d) row[d - 1] = static_cast<float>(running);
    }
    return k;
}

}  // namespace mocapseg
