// SPDX-License-Identifier: MIT
#include "mocapseg/stages/clip_pca.hpp"

#include "mocapseg/error.hpp"

#include <Eigen/Eigenvalues>

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <utility>

namespace mocapseg {
namespace {

// Quaternion features are O(1), so a clip whose centred frames have a total squared norm this small
// is a held pose up to rounding (the mean of equal values need not reproduce them exactly).
constexpr double kNoVarianceTotal = 1e-20;
// Eigenvalues below this share of the total are rounding noise of a lower-rank clip.
constexpr double kZeroEigenvalueShare = 1e-12;
// So that a cumulative share of exactly `variance_kept` counts despite rounding.
constexpr double kShareTolerance = 1e-10;

void require_valid_variance_kept(double variance_kept) {
    if (!(variance_kept > 0.0 && variance_kept <= 1.0))
        throw Error("clip_pca: expected variance_kept in (0, 1], found " + std::to_string(variance_kept));
}

ClipBasis empty_basis(Eigen::Index dimensions) { return {Eigen::MatrixXd(dimensions, 0), Eigen::VectorXd(0)}; }

/// The variance the kept axes must reach together.
double kept_variance_target(double total, double variance_kept) { return (variance_kept - kShareTolerance) * total; }

/// Fewest leading eigenvalues (descending) that reach `variance_kept` of `total`, not counting zeros.
Eigen::Index kept_axis_count(const Eigen::VectorXd& descending, double total, double variance_kept) {
    const double target = kept_variance_target(total, variance_kept);
    double cumulative = 0.0;
    Eigen::Index kept = 0;
    while (kept < descending.size() && descending[kept] > kZeroEigenvalueShare * total) {
        cumulative += descending[kept];
        ++kept;
        if (cumulative >= target) break;
    }
    return kept;
}

/// An eigenvector's sign is arbitrary; fix it so that both methods (and repeated runs) agree. The first
/// component of at least half the largest magnitude is made positive: unlike "the largest component",
/// this does not flip on ties of equal magnitude, which symmetric axes such as (1, 1) / sqrt(2) have.
void make_sign_deterministic(Eigen::Ref<Eigen::VectorXd> axis) {
    const double threshold = 0.5 * axis.cwiseAbs().maxCoeff();
    for (Eigen::Index i = 0; i < axis.size(); ++i) {
        if (std::abs(axis[i]) >= threshold) {
            if (axis[i] < 0.0) axis = -axis;
            return;
        }
    }
}

template <typename Matrix>
Eigen::SelfAdjointEigenSolver<Matrix> decompose(const Matrix& symmetric) {
    Eigen::SelfAdjointEigenSolver<Matrix> solver(symmetric);
    if (solver.info() != Eigen::Success)
        throw Error("clip_pca: the symmetric eigen-decomposition of a " + std::to_string(symmetric.rows()) + " x " +
                    std::to_string(symmetric.cols()) + " matrix did not converge");
    return solver;
}

/// A basis from its axes, leading first, and their eigenvalues (descending).
ClipBasis basis_of(Eigen::MatrixXd axes, const Eigen::VectorXd& eigenvalues) {
    for (Eigen::Index c = 0; c < axes.cols(); ++c) make_sign_deterministic(axes.col(c));
    return {std::move(axes), eigenvalues / eigenvalues.sum()};
}

/// The kept leading eigenpairs of a full decomposition (eigenvalues ascending, as the solver gives
/// them) of a matrix whose eigenvector u with eigenvalue lambda is the axis axis_of(u, lambda).
template <typename Solver, typename AxisOf>
ClipBasis leading_basis(const Solver& solver, double total, double variance_kept, Eigen::Index dimensions,
                        const AxisOf& axis_of) {
    const Eigen::VectorXd descending = solver.eigenvalues().reverse();
    const Eigen::Index kept = kept_axis_count(descending, total, variance_kept);
    const Eigen::Index last = descending.size() - 1;
    Eigen::MatrixXd axes(dimensions, kept);
    for (Eigen::Index c = 0; c < kept; ++c) axes.col(c) = axis_of(solver.eigenvectors().col(last - c), descending[c]);
    return basis_of(std::move(axes), descending.head(kept));
}

template <typename Vector>
struct Eigenpair {
    Vector vector;   // unit norm
    double value = 0.0;
};

/// The leading eigenpair of the symmetric positive semi-definite `gram` (of trace `total`) if its
/// eigenvalue alone reaches `target`, which most clips' leading axis does; nothing otherwise (or in
/// doubt). Power iteration suffices then: with the eigenvalue >= target and the others summing to at
/// most total - target, each step shrinks the error by (total - target) / target or more (1/9 when
/// 90% is kept), and it is far cheaper than a full decomposition of which one eigenvector is used.
template <typename Gram>
std::optional<Eigenpair<Eigen::Matrix<double, Gram::RowsAtCompileTime, 1, 0, Gram::MaxRowsAtCompileTime, 1>>>
dominant_eigenpair(const Gram& gram, double total, double target) {
    using Vector = Eigen::Matrix<double, Gram::RowsAtCompileTime, 1, 0, Gram::MaxRowsAtCompileTime, 1>;
    // A frame far from the mean has a large component along the leading axis: start from its column.
    Eigen::Index start = 0;
    gram.diagonal().maxCoeff(&start);
    Vector v = gram.col(start).normalized();
    // Steps that may pass before the Rayleigh quotient shows that the leading eigenvalue reaches the
    // target; a clip whose leading axis does (and whose start vector is not nearly orthogonal to it)
    // shows it within a few.
    constexpr int kProofSteps = 8;
    // Enough for any such clip to converge to rounding (0.111^40 = 1e-38).
    constexpr int kMaxSteps = 40;
    const double settled = 8.0 * std::numeric_limits<double>::epsilon();
    // From 80% on, each step shrinks the error 4-fold or more, so a change of `settled` means an
    // error of at most a third of it.
    const bool fast = target >= 0.8 * total;
    for (int step = 0; step < kMaxSteps && fast; ++step) {
        const Vector product = gram * v;
        const double rayleigh = v.dot(product);
        const Vector next = product.normalized();
        const double change = (next - v).cwiseAbs().maxCoeff();
        v = next;
        if (rayleigh < target) {
            if (step >= kProofSteps) return std::nullopt;
            continue;
        }
        if (change <= settled) return Eigenpair<Vector>{v, v.dot(gram * v)};
    }
    return std::nullopt;
}

/// Gram method on the centred frames stored one per column (dimensions x frames), so that every
/// entry of the small frames x frames Gram matrix is a dot product of two contiguous columns.
/// Frames and MaxFrames size the Gram matrix (and its solver) at compile time where they can.
template <int Frames, int MaxFrames = Frames>
ClipBasis gram_basis(const Eigen::MatrixXd& centred_columns, double total, double variance_kept) {
    using Gram = Eigen::Matrix<double, Frames, Frames, Eigen::ColMajor, MaxFrames, MaxFrames>;
    const Eigen::Index frames = centred_columns.cols();
    Gram gram(frames, frames);
    for (Eigen::Index j = 0; j < frames; ++j)
        for (Eigen::Index i = j; i < frames; ++i) gram(i, j) = gram(j, i) = centred_columns.col(i).dot(centred_columns.col(j));
    // A Gram eigenvector u with eigenvalue lambda maps to the unit covariance axis Xc^T u / sqrt(lambda).
    const auto axis_of = [&centred_columns](const auto& u, double lambda) -> Eigen::VectorXd {
        return centred_columns * u / std::sqrt(lambda);
    };
    if (const auto dominant = dominant_eigenpair(gram, total, kept_variance_target(total, variance_kept)))
        return basis_of(axis_of(dominant->vector, dominant->value), Eigen::VectorXd::Constant(1, dominant->value));
    return leading_basis(decompose(gram), total, variance_kept, centred_columns.rows(), axis_of);
}

ClipBasis covariance_basis(const Eigen::MatrixXd& centred_columns, double total, double variance_kept) {
    const Eigen::MatrixXd covariance = centred_columns * centred_columns.transpose();
    return leading_basis(decompose(covariance), total, variance_kept, covariance.rows(),
                         [](const auto& u, double) -> Eigen::VectorXd { return u; });
}

// Clips of up to this many frames (the default k is 15) need no heap for their Gram matrix.
constexpr int kStackFrames = 16;

}  // namespace

ClipBasis clip_pca(const Eigen::Ref<const Eigen::MatrixXd>& frames, double variance_kept, PcaMethod method) {
    require_valid_variance_kept(variance_kept);
    const Eigen::Index dimensions = frames.cols();
    if (frames.rows() < 2) return empty_basis(dimensions);

    const Eigen::MatrixXd centred_columns = (frames.rowwise() - frames.colwise().mean()).transpose();
    const double total = centred_columns.squaredNorm();   // the trace, i.e. the sum of all eigenvalues
    if (total <= kNoVarianceTotal) return empty_basis(dimensions);

    // Both matrices share their nonzero eigenvalues.
    if (method == PcaMethod::covariance || (method == PcaMethod::automatic && frames.rows() > dimensions))
        return covariance_basis(centred_columns, total, variance_kept);
    if (frames.rows() == 15) return gram_basis<15>(centred_columns, total, variance_kept);
    return frames.rows() <= kStackFrames ? gram_basis<Eigen::Dynamic, kStackFrames>(centred_columns, total, variance_kept)
                                         : gram_basis<Eigen::Dynamic>(centred_columns, total, variance_kept);
}

}  // namespace mocapseg
