// SPDX-License-Identifier: MIT
#include "mocapseg/stages/embedding.hpp"

#include "mocapseg/error.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Spectra/SymEigsShiftSolver.h>

#include <algorithm>
#include <sstream>
#include <stdexcept>
#include <string>

namespace mocapseg {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Spectra's shift-solve operator y = (L - shift I)^-1 x. With a negative shift L - shift I is positive
// definite, so a sparse LDL^T without numerical pivoting suffices. The clips' own (time) order keeps
// the fill inside each column's reach to its farthest neighbour, at most the band: about 25 entries
// per clip on motion capture, as few as a fill-reducing (AMD) ordering leaves, without its run time
// and its copies of the matrix. The shift is applied to the diagonal as the factorisation goes.
class ShiftedLaplacianSolve {
public:
    using Scalar = double;

    explicit ShiftedLaplacianSolve(const SparseMatrix& laplacian) : laplacian_(laplacian), size_(laplacian.rows()) {}

    // Past set_shift() only the factor is used, so the Laplacian may be freed then.
    Eigen::Index rows() const { return size_; }
    Eigen::Index cols() const { return size_; }

    void set_shift(double shift) {
        factor_.setShift(-shift);
        factor_.compute(laplacian_);
        if (factor_.info() != Eigen::Success) {
            std::ostringstream message;
            message << "spectral embedding: the LDL^T factorisation of L - (" << shift
                    << ") I failed; expected a symmetric positive semi-definite Laplacian";
            throw Error(message.str());
        }
    }

    void perform_op(const double* x_in, double* y_out) const {
        Eigen::Map<const Eigen::VectorXd> x(x_in, rows());
        Eigen::Map<Eigen::VectorXd> y(y_out, rows());
        y.noalias() = factor_.solve(x);
    }

private:
    const SparseMatrix& laplacian_;
    Eigen::Index size_;
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::NaturalOrdering<SparseMatrix::StorageIndex>> factor_;
};

// Lanczos basis size (Spectra needs m < ncv <= n); about 2m converges in a few restarts.
Eigen::Index lanczos_vectors(int m) { return std::max<Eigen::Index>(2 * m + 1, 20); }

// The shift only has to make L - shift I definite. Shift-invert separates the wanted eigenvalues by
// the ratios (lambda_k - shift) / (lambda_j - shift), and for long recordings these eigenvalues are
// tiny (~1e-7 at 70,000 clips), so the shift must be tinier still: -1e-3 x mean degree needed about
// 100 restarts there, -1e-8 x mean degree needs 3.
double negative_shift(const SparseMatrix& laplacian) {
    const double mean_degree = laplacian.diagonal().sum() / static_cast<double>(laplacian.rows());
    return -1e-8 * (mean_degree > 0.0 ? mean_degree : 1.0);
}

Embedding dense_embedding(const SparseMatrix& laplacian, int m) {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver{Eigen::MatrixXd(laplacian)};
    return {solver.eigenvalues().head(m), solver.eigenvectors().leftCols(m)};
}

// `owned`, when given, is `laplacian` itself, which is freed once factorised (the solver's
// constructor sets the shift).
Embedding sparse_embedding(const SparseMatrix& laplacian, int m, SparseMatrix* owned) {
    const Eigen::Index n = laplacian.rows();
    ShiftedLaplacianSolve op(laplacian);
    Spectra::SymEigsShiftSolver<ShiftedLaplacianSolve> solver(op, m, lanczos_vectors(m), negative_shift(laplacian));
    if (owned) SparseMatrix().swap(*owned);   // assigning an empty matrix would keep the storage
    solver.init();
    solver.compute(Spectra::SortRule::LargestMagn, 1000, 1e-10, Spectra::SortRule::SmallestAlge);
    if (solver.info() != Spectra::CompInfo::Successful)
        throw Error("spectral embedding did not converge: expected " + std::to_string(m) +
                    " eigenpairs of the " + std::to_string(n) + " x " + std::to_string(n) + " Laplacian, found " +
                    std::to_string(solver.eigenvalues().size()) + " after " +
                    std::to_string(solver.num_iterations()) + " restarts");
    return {solver.eigenvalues(), solver.eigenvectors()};
}

// A graph without edges has L = 0: every vector is an eigenvector of 0, so the unit vectors serve.
// (Lanczos cannot handle it: its Krylov space has dimension 1.)
Embedding edgeless_embedding(Eigen::Index clips, int m) {
    return {Eigen::VectorXd::Zero(m), Eigen::MatrixXd::Identity(clips, m)};
}

Embedding solve(const SparseMatrix& laplacian, int m, SparseMatrix* owned) {
    // Spectra needs m < ncv <= n; for such tiny graphs a dense solve is cheap anyway.
    if (laplacian.rows() <= lanczos_vectors(m)) return dense_embedding(laplacian, m);
    if (laplacian.cwiseAbs().sum() == 0.0) return edgeless_embedding(laplacian.rows(), m);
    try {
        return sparse_embedding(laplacian, m, owned);
    } catch (const Error&) {
        throw;
    } catch (const std::runtime_error& failure) {  // Spectra's numerical failures
        throw Error(std::string("spectral embedding did not converge: ") + failure.what());
    } catch (const std::logic_error& failure) {
        throw Error(std::string("spectral embedding did not converge: ") + failure.what());
    }
}

// Eigenvectors are defined up to sign; make the largest-magnitude component (the first one on a
// tie) positive so that results are reproducible.
void fix_signs(Eigen::MatrixXd& vectors) {
    for (Eigen::Index c = 0; c < vectors.cols(); ++c) {
        Eigen::Index largest = 0;
        vectors.col(c).cwiseAbs().maxCoeff(&largest);
        if (vectors(largest, c) < 0.0) vectors.col(c) = -vectors.col(c);
    }
}

}  // namespace

namespace {

Embedding checked_embedding(const SparseMatrix& laplacian, int m, SparseMatrix* owned) {
    if (laplacian.rows() != laplacian.cols())
        throw Error("spectral embedding: expected a square Laplacian, found " + std::to_string(laplacian.rows()) +
                    " x " + std::to_string(laplacian.cols()));
    if (m < 1 || m > laplacian.rows())
        throw Error("spectral embedding: the number of eigenvectors must be in [1, " +
                    std::to_string(laplacian.rows()) + "] (the number of clips), found " + std::to_string(m));
    Embedding embedding = solve(laplacian, m, owned);
    fix_signs(embedding.vectors);
    return embedding;
}

}  // namespace

Embedding spectral_embedding(const Eigen::SparseMatrix<double>& laplacian, int m) {
    return checked_embedding(laplacian, m, nullptr);
}

Embedding spectral_embedding(Eigen::SparseMatrix<double>&& laplacian, int m) {
    return checked_embedding(laplacian, m, &laplacian);
}

}  // namespace mocapseg
