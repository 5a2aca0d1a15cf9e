// SPDX-License-Identifier: MIT
#pragma once
// Similarity of two clips: the paper's Algorithm 1.
//
// Both bases' weights are shared out axis by axis like the Euclidean algorithm: starting from the
// leading axes p_1 and q_1, the smaller of the two remaining weights is taken as a share, the share
// is multiplied by |p_i . q_j| and added to the similarity, the share is subtracted from both, and
// whichever axis has no weight left is replaced by its successor. Weight that is left over when one
// basis runs out is added at the end with the last pair's |p_i . q_j|. Example: weights (0.8, 0.2)
// against (0.5, 0.3, 0.2) share 0.8 = 0.5 + 0.3, so s = 0.5|p1.q1| + 0.3|p1.q2| + 0.2|p2.q3|.
//
// The result is in [0, 1] and symmetric. Two empty bases (held poses) have similarity 1; an empty
// basis and a non-empty one have similarity 0.
#include "mocapseg/stages/clip_pca.hpp"

namespace mocapseg {

double clip_similarity(const ClipBasis& a, const ClipBasis& b);

}  // namespace mocapseg
