// SPDX-License-Identifier: MIT
#pragma once
// Spectral embedding: the eigenvectors of the graph Laplacian with the smallest eigenvalues,
// computed with Spectra (shift-invert around a small negative shift, with a sparse LDL^T
// factorisation of the banded matrix).
//
//   mocapseg::Embedding e = mocapseg::spectral_embedding(graph.laplacian, 10);
//   // e.vectors: clips x 10, orthonormal columns; e.values: ascending
#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace mocapseg {

struct Embedding {
    Eigen::VectorXd values;    // m eigenvalues, ascending
    Eigen::MatrixXd vectors;   // n x m, column c belongs to values(c); each column has unit norm
};

/// The m eigenpairs of the symmetric positive semi-definite `laplacian` with the smallest
/// eigenvalues. Throws mocapseg::Error if m < 1, m > n, or the solver does not converge.
Embedding spectral_embedding(const Eigen::SparseMatrix<double>& laplacian, int m);

/// The same for a Laplacian handed over: it is freed as soon as it is factorised, which lowers the
/// peak memory of long recordings (by 12 MB at a million frames).
Embedding spectral_embedding(Eigen::SparseMatrix<double>&& laplacian, int m);

}  // namespace mocapseg
