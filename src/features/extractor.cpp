// SPDX-License-Identifier: MIT
#include "mocapseg/features/extractor.hpp"

#include "mocapseg/error.hpp"
#include "detail/text_scan.hpp"
#include "detail/math.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <utility>

namespace mocapseg {
namespace {

/// Left-multiplies `q` by the rotation of `angle` radians about the fixed axis `axis` (0 = x, 1 = y,
/// 2 = z), i.e. applies that rotation after `q`. This runs for every angle of every frame, so the
/// product (c + s e_axis) q is written out: the general one would add only zero terms to these.
Eigen::Quaterniond rotated_about_axis(const Eigen::Quaterniond& q, int axis, double angle) {
    const double half = 0.5 * angle;
    const double c = std::cos(half);
    const double s = std::sin(half);
    const double w = q.w(), x = q.x(), y = q.y(), z = q.z();
    switch (axis) {
        case 0: return {c * w - s * x, c * x + s * w, c * y - s * z, c * z + s * y};
        case 1: return {c * w - s * y, c * x + s * z, c * y + s * w, c * z - s * x};
        default: return {c * w - s * z, c * x - s * y, c * y + s * x, c * z + s * w};
    }
}

/// q and -q are the same rotation; w >= 0 makes the feature vector unique.
Eigen::Quaterniond with_nonnegative_w(const Eigen::Quaterniond& q) {
    return q.w() < 0.0 ? Eigen::Quaterniond(-q.coeffs()) : q;
}

double angle_in_radians(double angle, bool degrees) { return degrees ? angle * (detail::pi / 180.0) : angle; }

/// The rotations about `axes` (applied in order) by the angles angle_at(0), angle_at(1), ...
template <typename AngleAt>
Eigen::Quaterniond euler_quaternion(const std::vector<int>& axes, AngleAt angle_at, bool degrees) {
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    for (std::size_t i = 0; i < axes.size(); ++i)
        q = rotated_about_axis(q, axes[i], angle_in_radians(angle_at(i), degrees));
    return with_nonnegative_w(q);
}

void require_valid_axis(int axis, const std::string& context) {
    if (axis < 0 || axis > 2) throw Error(context + ": expected axis 0, 1 or 2, found " + std::to_string(axis));
}

/// Start of each bone's values in an AMC frame (see AmcFrame): all bones of the skeleton, back to back.
std::vector<int> amc_value_offsets(const Skeleton& skeleton) {
    std::vector<int> offsets;
    offsets.reserve(skeleton.bones.size());
    int next = 0;
    for (const Bone& bone : skeleton.bones) {
        offsets.push_back(next);
        next += static_cast<int>(bone.dofs.size());
    }
    return offsets;
}

int bvh_rotation_axis(BvhChannel channel) {
    switch (channel) {
        case BvhChannel::Xrotation: return 0;
        case BvhChannel::Yrotation: return 1;
        case BvhChannel::Zrotation: return 2;
        default: return -1;
    }
}

int largest_value_index(const std::vector<JointChannels>& joints) {
    int largest = -1;
    for (const JointChannels& joint : joints)
        for (int index : joint.value_index) largest = std::max(largest, index);
    return largest;
}

}  // namespace

const std::vector<std::string>& default_joints() {
    static const std::vector<std::string> joints = {
        "lowerback", "upperback", "thorax",  "lowerneck", "upperneck", "head",  "rhumerus",
        "rradius",   "lhumerus",  "lradius", "rfemur",    "rtibia",    "lfemur", "ltibia"};
    return joints;
}

Eigen::Quaterniond quaternion_from_euler(const std::vector<int>& axes, const double* angles, bool degrees) {
    for (int axis : axes) require_valid_axis(axis, "quaternion_from_euler");
    return euler_quaternion(axes, [angles](std::size_t i) { return angles[i]; }, degrees);
}

FeatureExtractor::FeatureExtractor(std::vector<JointChannels> joints, bool degrees)
    : joints_(std::move(joints)), degrees_(degrees) {
    for (const JointChannels& joint : joints_) {
        if (joint.value_index.size() != joint.axes.size())
            throw Error("feature joint " + text::in_quotes(joint.name) + ": expected as many axes as value indices, found " +
                        std::to_string(joint.axes.size()) + " axes and " +
                        std::to_string(joint.value_index.size()) + " indices");
        for (std::size_t i = 0; i < joint.axes.size(); ++i) {
            require_valid_axis(joint.axes[i], "feature joint " + text::in_quotes(joint.name));
            if (joint.value_index[i] < 0)
                throw Error("feature joint " + text::in_quotes(joint.name) + ": expected a value index >= 0, found " +
                            std::to_string(joint.value_index[i]));
        }
    }
}

FeatureExtractor FeatureExtractor::for_amc(const Skeleton& skeleton, const std::vector<int>& bones_present,
                                           bool degrees, const std::vector<std::string>& joints,
                                           const std::string& source) {
    const std::vector<int> offsets = amc_value_offsets(skeleton);
    std::vector<JointChannels> channels;
    channels.reserve(joints.size());
    for (const std::string& name : joints) {
        const int bone_index = skeleton.find(name);
        if (bone_index < 0)
            throw Error(source, "feature joint " + text::in_quotes(name) + " is not a bone of skeleton '" + text::shown(skeleton.name) + "'");
        const Bone& bone = skeleton.bones[static_cast<std::size_t>(bone_index)];
        JointChannels joint{name, {}, {}};
        for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
            const int axis = rotation_axis(bone.dofs[d]);
            if (axis < 0) continue;   // translations and bone length are not rotations
            joint.value_index.push_back(offsets[static_cast<std::size_t>(bone_index)] + static_cast<int>(d));
            joint.axes.push_back(axis);
        }
        // A bone without rotations would give constant features, as a BVH joint without rotation channels would.
        if (joint.axes.empty())
            throw Error(source, "feature joint " + text::in_quotes(name) + " has no rotational dofs in skeleton '" +
                                    text::shown(skeleton.name) + "'; choose joints that rotate");
        const bool present =
            std::find(bones_present.begin(), bones_present.end(), bone_index) != bones_present.end();
        if (!present)
            throw Error(source, "feature joint " + text::in_quotes(name) + " has rotational dofs but no values in the motion");
        channels.push_back(std::move(joint));
    }
    return FeatureExtractor(std::move(channels), degrees);
}

FeatureExtractor FeatureExtractor::for_bvh(const BvhHierarchy& hierarchy, const BvhJointMap& map,
                                           const std::vector<std::string>& joints, const std::string& source) {
    std::vector<JointChannels> channels;
    channels.reserve(joints.size());
    for (const std::string& name : joints) {
        const auto mapped = map.find(name);
        if (mapped == map.end())
            throw Error(source, "feature joint " + text::in_quotes(name) + " has no entry in the BVH joint map");
        const int joint_index = hierarchy.find(mapped->second);
        if (joint_index < 0)
            throw Error(source, "BVH joint " + text::in_quotes(mapped->second) + " (for feature joint " + text::in_quotes(name) +
                                    ") is not in the hierarchy");
        const BvhJoint& bvh_joint = hierarchy.joints[static_cast<std::size_t>(joint_index)];
        JointChannels joint{name, {}, {}};
        // BVH lists the outermost rotation first, so the last-listed one is applied first.
        for (std::size_t c = bvh_joint.channels.size(); c-- > 0;) {
            const int axis = bvh_rotation_axis(bvh_joint.channels[c]);
            if (axis < 0) continue;
            joint.value_index.push_back(bvh_joint.first_channel + static_cast<int>(c));
            joint.axes.push_back(axis);
        }
        if (joint.axes.empty())
            throw Error(source, "BVH joint " + text::in_quotes(mapped->second) + " (for feature joint " + text::in_quotes(name) +
                                    ") has no rotation channels");
        channels.push_back(std::move(joint));
    }
    return FeatureExtractor(std::move(channels), true);   // BVH angles are always degrees
}

void FeatureExtractor::extract(const double* frame_values, double* out) const {
    for (const JointChannels& joint : joints_) {
        const Eigen::Quaterniond q = euler_quaternion(
            joint.axes, [&](std::size_t i) { return frame_values[joint.value_index[i]]; }, degrees_);
        out[0] = q.w();
        out[1] = q.x();
        out[2] = q.y();
        out[3] = q.z();
        out += 4;
    }
}

Eigen::MatrixXd FeatureExtractor::extract_all(const Eigen::MatrixXd& frame_values) const {
    const int largest_index = largest_value_index(joints_);
    if (largest_index >= frame_values.cols())
        throw Error("feature extraction: expected frames of at least " + std::to_string(largest_index + 1) +
                    " values, found " + std::to_string(frame_values.cols()));
    // extract() wants each frame's values contiguous, i.e. one column of the transpose.
    const Eigen::MatrixXd frames_by_column = frame_values.transpose();
    Eigen::MatrixXd features_by_column(dimension(), frame_values.rows());
    for (Eigen::Index f = 0; f < frame_values.rows(); ++f)
        extract(frames_by_column.col(f).data(), features_by_column.col(f).data());
    return features_by_column.transpose();
}

}  // namespace mocapseg
