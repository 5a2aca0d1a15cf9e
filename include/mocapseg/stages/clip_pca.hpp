// SPDX-License-Identifier: MIT
#pragma once
// Principal axes of one clip (rows = frames, columns = feature dimensions).
//
// The clip's frames are centred; the axes are the eigenvectors of their covariance, sorted by
// decreasing variance, and we keep the fewest leading axes whose variances sum to at least
// `variance_kept` of the total. weights are the kept eigenvalues divided by their sum (so they sum
// to 1). A clip with no variance (one frame, or a held pose) has an empty basis: zero axes.
//
//   mocapseg::ClipBasis b = mocapseg::clip_pca(features.middleRows(0, 15), 0.90);
//   // b.axes: 56 x r, orthonormal columns; b.weights: r values, decreasing, summing to 1
#include "mocapseg/detail/option_field.hpp"

#include <Eigen/Core>

namespace mocapseg {

/// The clip PCA stage's setting.
struct PcaOptions {
    double variance_kept = 0.90;   // share of a clip's variance its axes keep

    template <class Self, class Visit>
    static void fields(Self& self, Visit&& visit) {
        visit(self.variance_kept, OptionField{"variance", "variance", "share of a clip's variance its PCA axes keep",
                                              "variance kept", "in (0, 1]", 0, 1, true});
    }
};

struct ClipBasis {
    Eigen::MatrixXd axes;      // dimensions x r, orthonormal columns, leading axis first
    Eigen::VectorXd weights;   // r normalised eigenvalues, decreasing, summing to 1
};

/// How the eigen-decomposition is done; both give the same axes and weights.
enum class PcaMethod {
    gram,        // eigenvectors of the k x k Gram matrix of the centred frames (cheap: k << dimensions)
    covariance,  // eigenvectors of the dimensions x dimensions covariance matrix
    automatic    // the smaller of the two: O(k d min(k, d) + min(k, d)^3), never cubic in a long clip
};

ClipBasis clip_pca(const Eigen::Ref<const Eigen::MatrixXd>& frames, double variance_kept = PcaOptions{}.variance_kept,
                   PcaMethod method = PcaMethod::automatic);

}  // namespace mocapseg
