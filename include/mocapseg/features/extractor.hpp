// SPDX-License-Identifier: MIT
#pragma once
// Per-frame features: each chosen joint's rotation as a unit quaternion (w, x, y, z), 4 values per
// joint, in the order of the joint list. The default list is the paper's 14 joints, giving 56 values.
//
// Rotation convention. A joint's Euler angles are applied in the order of its channels: for an ASF
// bone with `dof rx ry rz` the rotation is R = Rz(rz) * Ry(ry) * Rx(rx) (x applied first, as in the
// CMU/Acclaim convention); axes the bone lacks are 0 degrees. A BVH joint's CHANNELS list the
// outermost rotation first ("Zrotation Xrotation Yrotation" is R = Rz * Rx * Ry), so BVH channels
// are applied last-listed first. Each rotation is about the fixed parent-frame axis, right-handed,
// and the quaternion's sign is chosen so that w >= 0. Translations are ignored.
//
//   mocapseg::AmcMotion motion = mocapseg::read_amc("86_01.amc", skeleton);
//   auto features = mocapseg::FeatureExtractor::for_amc(skeleton, motion.bones_present, motion.degrees);
//   Eigen::MatrixXd x = features.extract_all(motion.values);   // frames x 56
#include "mocapseg/features/joint_map.hpp"
#include "mocapseg/io/skeleton.hpp"

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <string>
#include <vector>

namespace mocapseg {

/// The paper's 14 joints: lowerback, upperback, thorax, lowerneck, upperneck, head, rhumerus,
/// rradius, lhumerus, lradius, rfemur, rtibia, lfemur, ltibia.
const std::vector<std::string>& default_joints();

/// Rotation of `axes.size()` Euler angles applied in order (axes[0] first): 0 = x, 1 = y, 2 = z.
/// Returns a unit quaternion with w >= 0.
Eigen::Quaterniond quaternion_from_euler(const std::vector<int>& axes, const double* angles, bool degrees);

/// Where one joint's rotation angles sit in a frame's value array, in the order they are applied.
struct JointChannels {
    std::string name;
    std::vector<int> value_index;   // index into the frame's values
    std::vector<int> axes;          // 0 = x, 1 = y, 2 = z, same length as value_index
};

class FeatureExtractor {
public:
    FeatureExtractor(std::vector<JointChannels> joints, bool degrees);

    /// For AMC frames of `skeleton` whose lines carry the bones `bones_present` (AmcReader::bones_present()
    /// after the first frame, or AmcMotion::bones_present). Throws mocapseg::Error naming `source` if
    /// a joint is not in the skeleton, or has dofs but no values in the motion.
    static FeatureExtractor for_amc(const Skeleton& skeleton, const std::vector<int>& bones_present, bool degrees,
                                    const std::vector<std::string>& joints = default_joints(),
                                    const std::string& source = "motion");

    /// For BVH motion lines of `hierarchy`, with `map` from feature joint to BVH joint name.
    static FeatureExtractor for_bvh(const BvhHierarchy& hierarchy, const BvhJointMap& map,
                                    const std::vector<std::string>& joints = default_joints(),
                                    const std::string& source = "bvh");

    int dimension() const { return 4 * static_cast<int>(joints_.size()); }
    const std::vector<JointChannels>& joints() const { return joints_; }

    /// Writes dimension() values (w, x, y, z per joint) for one frame's values to `out`.
    void extract(const double* frame_values, double* out) const;

    /// All frames of a loaded motion: one row per frame.
    Eigen::MatrixXd extract_all(const Eigen::MatrixXd& frame_values) const;

private:
    std::vector<JointChannels> joints_;
    bool degrees_;
};

}  // namespace mocapseg
