// SPDX-License-Identifier: MIT
#include "shared_behaviours.hpp"

#include "mocapseg/stages/behaviours.hpp"

#include <Eigen/Core>
#include <Eigen/QR>

#include <chrono>
#include <cmath>
#include <ctime>
#include <random>
#include <set>

namespace bench {
namespace {

constexpr int kFeatures = 55;      // the CMU skeleton's rotational degrees of freedom the features keep
constexpr int kBehaviours = 400;

struct Behaviour {
    Eigen::VectorXd pose, motion;
    Eigen::MatrixXd axes;   // d x 3, orthonormal
};

// A projector sum_i w_i a_i a_i^T packed as SegmentSummary::subspace is (result.hpp): upper triangle
// row by row, off-diagonal entries times sqrt(2), unit norm, a last entry for "still" left 0.
std::vector<float> packed_subspace(const Eigen::MatrixXd& axes) {
    static const double weights[] = {0.6, 0.3, 0.1};
    Eigen::MatrixXd projector = Eigen::MatrixXd::Zero(axes.rows(), axes.rows());
    for (Eigen::Index i = 0; i < axes.cols(); ++i) projector += weights[i] * axes.col(i) * axes.col(i).transpose();
    std::vector<float> packed;
    double norm2 = 0.0;
    for (Eigen::Index i = 0; i < projector.rows(); ++i)
        for (Eigen::Index j = i; j < projector.cols(); ++j) {
            const double v = projector(i, j) * (i == j ? 1.0 : std::sqrt(2.0));
            packed.push_back(static_cast<float>(v));
            norm2 += v * v;
        }
    for (float& v : packed) v = static_cast<float>(v / std::sqrt(norm2));
    packed.push_back(0.0f);
    return packed;
}

std::vector<float> as_floats(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

std::vector<SegmentSummaries> synthetic_archive(int recordings) {
    std::mt19937_64 random(20261218);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    const auto gaussian = [&](Eigen::Index n, double sigma) {
        Eigen::VectorXd v(n);
        for (Eigen::Index i = 0; i < n; ++i) v[i] = sigma * normal(random);
        return v;
    };
    std::vector<Behaviour> behaviours;
    for (int b = 0; b < kBehaviours; ++b) {
        Behaviour behaviour;
        behaviour.pose = Eigen::VectorXd::NullaryExpr(kFeatures, [&] { return uniform(random) - 0.5; });
        behaviour.motion = gaussian(kFeatures, 1.0).cwiseAbs();
        Eigen::MatrixXd raw(kFeatures, 3);
        for (int c = 0; c < 3; ++c) raw.col(c) = gaussian(kFeatures, 1.0);
        behaviour.axes = Eigen::HouseholderQR<Eigen::MatrixXd>(raw).householderQ() * Eigen::MatrixXd::Identity(kFeatures, 3);
        behaviours.push_back(std::move(behaviour));
    }
    std::vector<SegmentSummaries> archive(static_cast<std::size_t>(recordings));
    for (SegmentSummaries& recording : archive) {
        const Eigen::VectorXd offset = gaussian(kFeatures, 0.3);   // this take's subject and calibration
        std::vector<int> done;
        for (int n = 3 + static_cast<int>(uniform(random) * 3); static_cast<int>(done.size()) < n;)
            done.push_back(static_cast<int>(uniform(random) * kBehaviours));
        const int segments = 4 + static_cast<int>(uniform(random) * 5);
        for (int s = 0; s < segments; ++s) {
            const Behaviour& b = behaviours[static_cast<std::size_t>(done[static_cast<std::size_t>(s) % done.size()])];
            Eigen::MatrixXd axes = b.axes;
            for (int c = 0; c < 3; ++c) axes.col(c) = (axes.col(c) + gaussian(kFeatures, 0.03)).normalized();
            const double speed = 0.5 + uniform(random);
            mocapseg::SegmentSummary summary;
            summary.pose = as_floats(b.pose + offset + gaussian(kFeatures, 0.01));
            summary.motion = as_floats(speed * b.motion.cwiseProduct(Eigen::VectorXd::Ones(kFeatures) + gaussian(kFeatures, 0.02)));
            summary.subspace = packed_subspace(axes);
            recording.push_back(std::move(summary));
        }
    }
    return archive;
}

nlohmann::json time_archive_grouping(const std::vector<SegmentSummaries>& archive) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();   // the process's CPU time: on a loaded machine, wall time is not
    const std::vector<std::vector<int>> ids = mocapseg::group_summaries(archive);
    const double cpu_ms = 1e3 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC;
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::set<int> behaviours;
    std::uint64_t checksum = 1469598103934665603ULL;   // FNV-1a over every id in order
    std::size_t segments = 0;
    for (const std::vector<int>& recording : ids)
        for (const int id : recording) {
            behaviours.insert(id);
            checksum = (checksum ^ static_cast<std::uint64_t>(id)) * 1099511628211ULL;
            ++segments;
        }
    return {{"recordings", archive.size()}, {"segments", segments}, {"ms", ms}, {"cpu_ms", cpu_ms},
            {"behaviours", behaviours.size()}, {"checksum", std::to_string(checksum)}};
}

}  // namespace bench
