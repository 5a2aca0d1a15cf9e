// SPDX-License-Identifier: MIT
#include "mocapseg/stages/kmeans.hpp"

#include "mocapseg/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>

namespace mocapseg {
namespace {

using Eigen::Index;

std::uint64_t splitmix64(std::uint64_t& state) {
    state += 0x9E3779B97F4A7C15ULL;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

// xoshiro256** (Blackman & Vigna): fixed arithmetic, so the same seed gives the same numbers everywhere.
class Random {
public:
    // Restart r gets its own stream: the seed is hashed and combined with r before expanding the state.
    Random(std::uint64_t seed, int restart) {
        std::uint64_t mixer = seed;
        std::uint64_t stream = splitmix64(mixer) ^ static_cast<std::uint64_t>(restart);
        for (std::uint64_t& word : state_) word = splitmix64(stream);
    }

    // Uniform in [0, 1) from the top 53 bits.
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

    // Uniform in [0, n).
    Index index(Index n) { return std::min(n - 1, static_cast<Index>(uniform() * static_cast<double>(n))); }

private:
    static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

    std::uint64_t next() {
        const std::uint64_t result = rotl(state_[1] * 5, 7) * 9;
        const std::uint64_t t = state_[1] << 17;
        state_[2] ^= state_[0];
        state_[3] ^= state_[1];
        state_[1] ^= state_[2];
        state_[0] ^= state_[3];
        state_[2] ^= t;
        state_[3] = rotl(state_[3], 45);
        return result;
    }

    std::uint64_t state_[4];
};

// Points and centres are stored one per column so that each is contiguous; a plain loop over the
// few dimensions is much faster than an Eigen expression of dynamic size here.
double squared_distance(const Eigen::MatrixXd& a, Index i, const Eigen::MatrixXd& b, Index j) {
    const double* x = a.data() + i * a.rows();
    const double* y = b.data() + j * b.rows();
    double sum = 0.0;
    for (Index k = 0; k < a.rows(); ++k) {
        const double difference = x[k] - y[k];
        sum += difference * difference;
    }
    return sum;
}

// k-means++: the first centre uniformly, each further one with probability proportional to the
// squared distance to the nearest centre chosen so far.
Eigen::MatrixXd seed_centres(const Eigen::MatrixXd& data, int clusters, Random& random) {
    const Index n = data.cols();
    Eigen::MatrixXd centres(data.rows(), clusters);
    centres.col(0) = data.col(random.index(n));
    Eigen::VectorXd nearest(n);
    for (Index i = 0; i < n; ++i) nearest(i) = squared_distance(data, i, centres, 0);
    for (int c = 1; c < clusters; ++c) {
        const double total = nearest.sum();
        Index chosen = 0;
        if (total > 0.0) {
            // Walk the cumulative sum; rounding may leave target unreached, then the last candidate wins.
            const double target = random.uniform() * total;
            double cumulative = 0.0;
            for (Index i = 0; i < n; ++i) {
                if (nearest(i) <= 0.0) continue;
                chosen = i;
                cumulative += nearest(i);
                if (cumulative > target) break;
            }
        } else {
            chosen = random.index(n);  // every point coincides with a centre
        }
        centres.col(c) = data.col(chosen);
        for (Index i = 0; i < n; ++i) nearest(i) = std::min(nearest(i), squared_distance(data, i, centres, c));
    }
    return centres;
}

// Hamerly's bounds (J. Hamerly, "Making k-means even faster", 2010): with upper >= the distance of a
// point to its centre and lower <= its distance to every other centre, a point whose upper bound is
// below max(lower, half the distance from its centre to the nearest other centre) cannot move, so
// once the clustering settles almost no distances are computed. The labels are those of plain Lloyd.
struct Bounds {
    Eigen::VectorXd upper;
    Eigen::VectorXd lower;
};

// Half the distance from each centre to its nearest other centre (infinite for a single centre).
Eigen::VectorXd half_gaps(const Eigen::MatrixXd& centres) {
    Eigen::VectorXd gaps = Eigen::VectorXd::Constant(centres.cols(), std::numeric_limits<double>::infinity());
    for (Index a = 0; a < centres.cols(); ++a)
        for (Index b = a + 1; b < centres.cols(); ++b) {
            const double half = 0.5 * std::sqrt(squared_distance(centres, a, centres, b));
            gaps(a) = std::min(gaps(a), half);
            gaps(b) = std::min(gaps(b), half);
        }
    return gaps;
}

// Moves each point to its nearest centre. A point only leaves its centre for a strictly nearer one,
// so ties (duplicate points, coincident centres) cannot make labels oscillate. A label of -1 (no
// centre yet) always gets a full search. Returns whether any label changed.
bool assign(const Eigen::MatrixXd& data, const Eigen::MatrixXd& centres, std::vector<int>& labels, Bounds& bounds) {
    const Eigen::VectorXd gaps = half_gaps(centres);
    bool changed = false;
    for (Index i = 0; i < data.cols(); ++i) {
        const int current = labels[static_cast<std::size_t>(i)];
        if (current >= 0) {
            const double bound = std::max(bounds.lower(i), gaps(current));
            if (bounds.upper(i) <= bound) continue;
            bounds.upper(i) = std::sqrt(squared_distance(data, i, centres, current));
            if (bounds.upper(i) <= bound) continue;
        }
        int best = current;
        double best_distance =
            current >= 0 ? squared_distance(data, i, centres, current) : std::numeric_limits<double>::infinity();
        double second_distance = std::numeric_limits<double>::infinity();
        for (int c = 0; c < centres.cols(); ++c) {
            if (c == current) continue;
            const double distance = squared_distance(data, i, centres, c);
            if (distance < best_distance) {
                second_distance = best_distance;
                best_distance = distance;
                best = c;
            } else {
                second_distance = std::min(second_distance, distance);
            }
        }
        changed = changed || best != current;
        labels[static_cast<std::size_t>(i)] = best;
        bounds.upper(i) = std::sqrt(best_distance);
        bounds.lower(i) = std::sqrt(second_distance);
    }
    return changed;
}

// Gives every empty cluster the point farthest from its centre, taken only from clusters with more
// than one point so that no new empty cluster appears (one always exists while clusters <= points).
// A moved point's bounds are reset so that its next assignment searches all centres. Returns
// whether any point moved.
bool reseed_empty_clusters(const Eigen::MatrixXd& data, const Eigen::MatrixXd& centres, std::vector<int>& labels,
                           Bounds& bounds) {
    std::vector<Index> sizes(static_cast<std::size_t>(centres.cols()), 0);
    for (int label : labels) ++sizes[static_cast<std::size_t>(label)];
    if (std::find(sizes.begin(), sizes.end(), 0) == sizes.end()) return false;
    Eigen::VectorXd distances(data.cols());
    for (Index i = 0; i < data.cols(); ++i)
        distances(i) = squared_distance(data, i, centres, labels[static_cast<std::size_t>(i)]);
    for (int c = 0; c < centres.cols(); ++c) {
        if (sizes[static_cast<std::size_t>(c)] > 0) continue;
        Index farthest = -1;
        for (Index i = 0; i < data.cols(); ++i)
            if (sizes[static_cast<std::size_t>(labels[static_cast<std::size_t>(i)])] > 1 &&
                (farthest < 0 || distances(i) > distances(farthest)))
                farthest = i;
        --sizes[static_cast<std::size_t>(labels[static_cast<std::size_t>(farthest)])];
        labels[static_cast<std::size_t>(farthest)] = c;
        sizes[static_cast<std::size_t>(c)] = 1;
        distances(farthest) = 0.0;
        bounds.upper(farthest) = std::numeric_limits<double>::infinity();
        bounds.lower(farthest) = 0.0;
    }
    return true;
}

// Keeps the bounds valid after the centres moved from `before` to `after`.
void move_bounds(const Eigen::MatrixXd& before, const Eigen::MatrixXd& after, const std::vector<int>& labels,
                 Bounds& bounds) {
    Eigen::VectorXd moved(after.cols());
    for (Index c = 0; c < after.cols(); ++c) moved(c) = std::sqrt(squared_distance(before, c, after, c));
    Index farthest = 0;
    const double largest = moved.maxCoeff(&farthest);
    double second_largest = 0.0;
    for (Index c = 0; c < moved.size(); ++c)
        if (c != farthest) second_largest = std::max(second_largest, moved(c));
    for (Index i = 0; i < static_cast<Index>(labels.size()); ++i) {
        const int label = labels[static_cast<std::size_t>(i)];
        bounds.upper(i) += moved(label);
        bounds.lower(i) -= label == farthest ? second_largest : largest;
    }
}

// Every cluster is non-empty when this is called.
Eigen::MatrixXd cluster_means(const Eigen::MatrixXd& data, const std::vector<int>& labels, int clusters) {
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(data.rows(), clusters);
    Eigen::VectorXd sizes = Eigen::VectorXd::Zero(clusters);
    for (Index i = 0; i < data.cols(); ++i) {
        sums.col(labels[static_cast<std::size_t>(i)]) += data.col(i);
        sizes(labels[static_cast<std::size_t>(i)]) += 1.0;
    }
    return sums.array().rowwise() / sizes.transpose().array();
}

double inertia_of(const Eigen::MatrixXd& data, const Eigen::MatrixXd& centres, const std::vector<int>& labels) {
    double inertia = 0.0;
    for (Index i = 0; i < data.cols(); ++i)
        inertia += squared_distance(data, i, centres, labels[static_cast<std::size_t>(i)]);
    return inertia;
}

struct Clustering {
    std::vector<int> labels;
    Eigen::MatrixXd centres;  // one per column
    double inertia = 0.0;
};

Clustering lloyd(const Eigen::MatrixXd& data, const KMeansOptions& options, int restart) {
    Random random(options.seed, restart);
    Clustering result;
    result.centres = seed_centres(data, options.clusters, random);
    result.labels.assign(static_cast<std::size_t>(data.cols()), -1);
    Bounds bounds{Eigen::VectorXd::Zero(data.cols()), Eigen::VectorXd::Zero(data.cols())};
    for (int iteration = 0; iteration < options.max_iterations; ++iteration) {
        const bool reassigned = assign(data, result.centres, result.labels, bounds);
        const bool reseeded = reseed_empty_clusters(data, result.centres, result.labels, bounds);
        Eigen::MatrixXd means = cluster_means(data, result.labels, options.clusters);
        move_bounds(result.centres, means, result.labels, bounds);
        result.centres = std::move(means);
        if (!reassigned && !reseeded) break;
    }
    result.inertia = inertia_of(data, result.centres, result.labels);
    return result;
}

// Labels renumbered in order of first appearance; centres (one per row) permuted to match.
KMeansResult renumbered(const Clustering& clustering) {
    const Index clusters = clustering.centres.cols();
    std::vector<int> new_label(static_cast<std::size_t>(clusters), -1);
    int next = 0;
    KMeansResult result;
    result.labels.reserve(clustering.labels.size());
    for (int label : clustering.labels) {
        int& mapped = new_label[static_cast<std::size_t>(label)];
        if (mapped < 0) mapped = next++;
        result.labels.push_back(mapped);
    }
    result.centers.resize(clusters, clustering.centres.rows());
    for (Index c = 0; c < clusters; ++c)
        result.centers.row(new_label[static_cast<std::size_t>(c)]) = clustering.centres.col(c).transpose();
    result.inertia = clustering.inertia;
    return result;
}

void validate(const Eigen::MatrixXd& points, const KMeansOptions& options) {
    if (options.clusters < 1 || options.clusters > points.rows())
        throw Error("k-means clusters must be in [1, " + std::to_string(points.rows()) +
                    "] (the number of points), found " + std::to_string(options.clusters));
    if (options.restarts < 1) throw Error("k-means restarts must be >= 1, found " + std::to_string(options.restarts));
    if (options.max_iterations < 1)
        throw Error("k-means max_iterations must be >= 1, found " + std::to_string(options.max_iterations));
    for (Index column = 0; column < points.cols(); ++column)
        for (Index row = 0; row < points.rows(); ++row)
            if (!std::isfinite(points(row, column)))
                throw Error("k-means points must be finite, found a non-finite value at row " + std::to_string(row) +
                            ", column " + std::to_string(column));
}

}  // namespace

KMeansResult kmeans(const Eigen::MatrixXd& points, const KMeansOptions& options) {
    validate(points, options);
    const Eigen::MatrixXd data = points.transpose();
    Clustering best;
    for (int restart = 0; restart < options.restarts; ++restart) {
        Clustering candidate = lloyd(data, options, restart);
        if (restart == 0 || candidate.inertia < best.inertia) best = std::move(candidate);
    }
    return renumbered(best);
}

}  // namespace mocapseg
