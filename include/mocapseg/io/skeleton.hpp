// SPDX-License-Identifier: MIT
#pragma once
// The skeleton models the readers fill and the features read: an ASF Skeleton (bones, their degrees
// of freedom, the hierarchy) and a BVH hierarchy (joints, offsets, channels).
//
// An ASF skeleton becomes a Skeleton whose bone 0 is the root (name "root", dofs from `:root order`);
// the other bones follow in file order.
#include <Eigen/Core>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace mocapseg {

/// One degree of freedom of a bone, as named in an ASF `dof` line or `:root order`.
enum class Dof { tx, ty, tz, rx, ry, rz, l };

/// Rotation axis of a rotational dof: 0 = x, 1 = y, 2 = z; -1 for translations and `l`.
int rotation_axis(Dof dof);

struct Bone {
    int id = 0;                      // the ASF `id` (0 for the root)
    std::string name;
    Eigen::Vector3d direction = Eigen::Vector3d::Zero();
    double length = 0.0;
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // the ASF `axis` angles, in the skeleton's angle unit
    std::string axis_order = "XYZ";                  // the ASF `axis` order, e.g. "XYZ"
    std::vector<Dof> dofs;                           // in the order the AMC lists the values
    std::vector<std::pair<double, double>> limits;   // one (min, max) per dof; empty if none given
    int parent = -1;                                 // index into Skeleton::bones; -1 for the root
    std::vector<int> children;                       // indices into Skeleton::bones
};

struct Skeleton {
    std::string name;
    std::string version;
    double mass = 1.0;
    double length = 1.0;              // `:units length`
    bool degrees = true;              // `:units angle deg|rad`
    Eigen::Vector3d root_position = Eigen::Vector3d::Zero();
    Eigen::Vector3d root_orientation = Eigen::Vector3d::Zero();
    std::vector<Bone> bones;          // bones[0] is the root

    /// Index of the bone called `name` in `bones`, or -1 when there is none.
    int find(std::string_view name) const;
};

enum class BvhChannel { Xposition, Yposition, Zposition, Xrotation, Yrotation, Zrotation };

struct BvhJoint {
    std::string name;                 // "End Site" joints are not listed
    int parent = -1;                  // index into BvhHierarchy::joints; -1 for the root
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    std::vector<BvhChannel> channels; // in file order
    int first_channel = 0;            // index of this joint's first value in a motion line
};

struct BvhHierarchy {
    std::vector<BvhJoint> joints;     // in file order; joints[0] is the root
    int channel_count = 0;

    /// Index of the joint called `name`, or -1.
    int find(const std::string& name) const;
};

}  // namespace mocapseg
