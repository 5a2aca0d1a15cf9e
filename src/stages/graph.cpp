// SPDX-License-Identifier: MIT
#include "mocapseg/stages/graph.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace mocapseg {
namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;
using StorageIndex = SparseMatrix::StorageIndex;

std::string number(double value) {
    std::ostringstream text;
    text << value;
    return text.str();
}

// A possible edge of one clip: the neighbour at signed clip offset `offset`, and its weight.
struct Candidate {
    int offset;
    double weight;
};

// Heavier first; on equal weight the nearer clip, then the earlier one, so selection is deterministic.
bool ranks_before(const Candidate& a, const Candidate& b) {
    if (a.weight != b.weight) return a.weight > b.weight;
    const int distance_a = std::abs(a.offset);
    const int distance_b = std::abs(b.offset);
    if (distance_a != distance_b) return distance_a < distance_b;
    return a.offset < b.offset;
}

// Throws unless `band` and `options` can make a graph; returns the largest similarity in the band.
double validate(const SimilarityBand& band, const GraphOptions& options) {
    if (!(options.sigma > 0.0) || !std::isfinite(options.sigma))
        throw Error("graph sigma must be a finite number > 0, found " + number(options.sigma));
    if (options.neighbours < 1)
        throw Error("graph neighbours must be >= 1, found " + std::to_string(options.neighbours));
    if (band.width < 1) throw Error("similarity band width must be >= 1, found " + std::to_string(band.width));
    if (band.clips < 0 || band.stored() != static_cast<std::size_t>(band.clips * band.width))
        throw Error("similarity band of " + std::to_string(band.clips) + " clips and width " +
                    std::to_string(band.width) + " must hold " + std::to_string(band.clips * band.width) +
                    " values, found " + std::to_string(band.stored()));
    double largest = 0.0;
    for (Eigen::Index i = 0; i < band.clips; ++i)
        for (int d = 1; d <= band.width && i + d < band.clips; ++d) {
            const double value = band.at(i, d);
            if (!(value >= 0.0) || !std::isfinite(value))
                throw Error("similarity of clips " + std::to_string(i) + " and " + std::to_string(i + d) +
                            " must be a finite number >= 0, found " + number(value));
            largest = std::max(largest, value);
        }
    return largest;
}

// kernel[d] = exp(-d^2 / 2 sigma^2) for d = 0..width.
std::vector<double> temporal_kernel(int width, double sigma) {
    std::vector<double> kernel(static_cast<std::size_t>(width) + 1);
    for (int d = 0; d <= width; ++d) kernel[static_cast<std::size_t>(d)] = std::exp(-d * d / (2.0 * sigma * sigma));
    return kernel;
}

// The weight of the edge between clips i and i + d (d >= 1).
double edge_weight(const SimilarityBand& band, const std::vector<double>& kernel, Eigen::Index i, int d) {
    return band.at(i, d) * kernel[static_cast<std::size_t>(d)];
}

// Each clip's K heaviest candidates (fewer where it has fewer edges of non-zero weight), as signed
// offsets to the neighbour: clip i's are offsets[i * K .. i * K + count[i]).
struct KeptNeighbours {
    int neighbours = 0;
    std::vector<int> offsets;
    std::vector<int> count;

    const int* begin(Eigen::Index i) const { return offsets.data() + i * neighbours; }
    const int* end(Eigen::Index i) const { return begin(i) + count[static_cast<std::size_t>(i)]; }
    bool keeps(Eigen::Index i, int offset) const { return std::find(begin(i), end(i), offset) != end(i); }
};

// Candidates are visited nearest first, kept in a short list sorted by ranks_before, and the search
// stops once even the largest similarity in the band, at the current distance, could not displace
// the K-th: the kernel only falls with distance, so a clip's heaviest edges are near it and it looks
// at a few dozen of its 2 x width candidates. The ranking is a strict total order, so the kept set is
// the same as a full sort's.
KeptNeighbours kept_neighbours(const SimilarityBand& band, const std::vector<double>& kernel, double largest,
                               int neighbours) {
    // bound[d]: the largest weight any candidate at distance d or more can have.
    std::vector<double> bound(kernel.size() + 1, 0.0);
    for (std::size_t d = kernel.size(); d-- > 0;) bound[d] = std::max(bound[d + 1], largest * kernel[d]);
    KeptNeighbours kept;
    kept.neighbours = neighbours;
    kept.offsets.assign(static_cast<std::size_t>(band.clips) * static_cast<std::size_t>(neighbours), 0);
    kept.count.assign(static_cast<std::size_t>(band.clips), 0);
    std::vector<Candidate> best;   // sorted by ranks_before, at most K
    best.reserve(static_cast<std::size_t>(neighbours) + 1);
    const auto offer = [&](const Candidate& c) {
        if (!(c.weight > 0.0)) return;   // zero weights are not edges at all
        if (best.size() == static_cast<std::size_t>(neighbours) && !ranks_before(c, best.back())) return;
        best.insert(std::upper_bound(best.begin(), best.end(), c, ranks_before), c);
        if (best.size() > static_cast<std::size_t>(neighbours)) best.pop_back();
    };
    for (Eigen::Index i = 0; i < band.clips; ++i) {
        best.clear();
        for (int d = 1; d <= band.width; ++d) {
            // Everything still to come is at distance d or more, so it loses to the K-th on weight or,
            // at equal weight, on distance.
            if (best.size() == static_cast<std::size_t>(neighbours) && bound[static_cast<std::size_t>(d)] <= best.back().weight)
                break;
            if (i - d >= 0) offer({-d, edge_weight(band, kernel, i - d, d)});
            if (i + d < band.clips) offer({d, edge_weight(band, kernel, i, d)});
        }
        std::transform(best.begin(), best.end(), kept.offsets.begin() + i * neighbours,
                       [](const Candidate& c) { return c.offset; });
        kept.count[static_cast<std::size_t>(i)] = static_cast<int>(best.size());
    }
    return kept;
}

// W: the edge {i, j} is in it when either end keeps it. Written straight into compressed column
// storage: one pass counts each column's entries, one fills them, then each column is sorted. An
// edge both ends keep is entered once, by its earlier clip.
SparseMatrix weight_matrix(const SimilarityBand& band, const std::vector<double>& kernel, const KeptNeighbours& kept) {
    const Eigen::Index n = band.clips;
    const auto entered_by = [&kept](Eigen::Index i, int offset) { return offset > 0 || !kept.keeps(i + offset, -offset); };
    std::vector<StorageIndex> count(static_cast<std::size_t>(n), 0);
    for (Eigen::Index i = 0; i < n; ++i)
        for (const int* o = kept.begin(i); o != kept.end(i); ++o)
            if (entered_by(i, *o)) {
                ++count[static_cast<std::size_t>(i)];
                ++count[static_cast<std::size_t>(i + *o)];
            }
    SparseMatrix weights(n, n);
    StorageIndex* outer = weights.outerIndexPtr();
    outer[0] = 0;
    for (Eigen::Index column = 0; column < n; ++column) outer[column + 1] = outer[column] + count[static_cast<std::size_t>(column)];
    weights.resizeNonZeros(outer[n]);
    StorageIndex* inner = weights.innerIndexPtr();
    double* value = weights.valuePtr();
    std::vector<StorageIndex> filled(outer, outer + n);
    for (Eigen::Index i = 0; i < n; ++i)
        for (const int* o = kept.begin(i); o != kept.end(i); ++o)
            if (entered_by(i, *o)) {
                const Eigen::Index j = i + *o;
                inner[filled[static_cast<std::size_t>(i)]++] = static_cast<StorageIndex>(j);
                inner[filled[static_cast<std::size_t>(j)]++] = static_cast<StorageIndex>(i);
            }
    for (Eigen::Index column = 0; column < n; ++column) {
        std::sort(inner + outer[column], inner + outer[column + 1]);
        for (StorageIndex k = outer[column]; k < outer[column + 1]; ++k) {
            const Eigen::Index row = inner[k];
            value[k] = edge_weight(band, kernel, std::min(row, column), static_cast<int>(std::abs(row - column)));
        }
    }
    return weights;
}

// L = D - W with the same sparsity as W plus the whole diagonal (stored even where the degree is 0).
SparseMatrix laplacian_of(const SparseMatrix& weights) {
    const Eigen::Index n = weights.cols();
    SparseMatrix laplacian(n, n);
    laplacian.resizeNonZeros(weights.nonZeros() + n);
    const StorageIndex* w_outer = weights.outerIndexPtr();
    const StorageIndex* w_inner = weights.innerIndexPtr();
    const double* w_value = weights.valuePtr();
    StorageIndex* outer = laplacian.outerIndexPtr();
    StorageIndex* inner = laplacian.innerIndexPtr();
    double* value = laplacian.valuePtr();
    StorageIndex position = 0;
    for (Eigen::Index column = 0; column < n; ++column) {
        outer[column] = position;
        double degree = 0.0;
        for (StorageIndex k = w_outer[column]; k < w_outer[column + 1]; ++k) degree += w_value[k];
        StorageIndex k = w_outer[column];
        for (; k < w_outer[column + 1] && w_inner[k] < column; ++k, ++position) {
            inner[position] = w_inner[k];
            value[position] = -w_value[k];
        }
        inner[position] = static_cast<StorageIndex>(column);
        value[position] = degree;
        ++position;
        for (; k < w_outer[column + 1]; ++k, ++position) {
            inner[position] = w_inner[k];
            value[position] = -w_value[k];
        }
    }
    outer[n] = position;
    return laplacian;
}

}  // namespace

int band_width(double sigma) {
    if (!(sigma > 0.0) || !std::isfinite(sigma))
        throw Error("graph sigma must be a finite number > 0, found " + number(sigma));
    return std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
}

Graph build_graph(const SimilarityBand& band, const GraphOptions& options) {
    const double largest = validate(band, options);
    const std::vector<double> kernel = temporal_kernel(band.width, options.sigma);
    // A clip has at most 2 x width candidates: a larger K keeps no more edges, only more memory.
    const int neighbours = std::min(options.neighbours, 2 * band.width);
    const KeptNeighbours kept = kept_neighbours(band, kernel, largest, neighbours);
    // Eigen 3.4's SparseMatrix has no move assignment, so the matrices are swapped into place.
    Graph graph{weight_matrix(band, kernel, kept), SparseMatrix()};
    SparseMatrix laplacian = laplacian_of(graph.weights);
    graph.laplacian.swap(laplacian);
    return graph;
}

}  // namespace mocapseg
