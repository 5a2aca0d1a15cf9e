// SPDX-License-Identifier: MIT
#pragma once
// Private to src/: rotations from and to three Euler angles about distinct fixed axes, for the
// writers and readers that turn quaternions into BVH channels.
#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace mocapseg::detail {

/// Axes 0 = x, 1 = y, 2 = z, in the order the rotations are applied (first applied first).
using EulerOrder = std::array<int, 3>;

/// The rotation R = R(order[2], a[2]) R(order[1], a[1]) R(order[0], a[0]) (a[0] applied first), radians.
inline Eigen::Quaterniond euler_rotation(const EulerOrder& order, const std::array<double, 3>& radians) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (int i = 0; i < 3; ++i) q = Eigen::AngleAxisd(radians[i], Eigen::Vector3d::Unit(order[i])) * q;
    return q;
}

/// `angle` plus the whole turns that bring it nearest to `near`.
inline double nearest_turn(double angle, double near) {
    const double turn = 2.0 * M_PI;
    return angle + turn * std::round((near - angle) / turn);
}

/// Angles (radians, in `order`, a[0] applied first) of the rotation `q`: of the two solutions, the one
/// nearest to `previous` (each angle by whole turns), so that successive frames' angles do not jump.
inline std::array<double, 3> euler_angles(const Eigen::Quaterniond& q, const EulerOrder& order,
                                          const std::array<double, 3>& previous = {0.0, 0.0, 0.0}) {
    // Eigen gives R = R(i, e0) R(j, e1) R(k, e2) for eulerAngles(i, j, k): the last applied first.
    const Eigen::Vector3d e = q.normalized().toRotationMatrix().eulerAngles(order[2], order[1], order[0]);
    // With three distinct axes, (e0 + pi, pi - e1, e2 + pi) is the same rotation.
    const std::array<std::array<double, 3>, 2> candidates{{{e[2], e[1], e[0]}, {e[2] + M_PI, M_PI - e[1], e[0] + M_PI}}};
    std::array<double, 3> best{};
    double best_distance = HUGE_VAL;
    for (const std::array<double, 3>& c : candidates) {
        std::array<double, 3> a{};
        double distance = 0.0;
        for (int i = 0; i < 3; ++i) {
            a[i] = nearest_turn(c[i], previous[i]);
            distance += (a[i] - previous[i]) * (a[i] - previous[i]);
        }
        if (distance < best_distance) best_distance = distance, best = a;
    }
    return best;
}

}  // namespace mocapseg::detail
