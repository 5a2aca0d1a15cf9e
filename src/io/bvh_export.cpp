// SPDX-License-Identifier: MIT
#include "mocapseg/io/bvh_export.hpp"

#include "mocapseg/error.hpp"
#include "detail/euler.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

namespace mocapseg {
namespace {

constexpr double degrees_per_radian = 180.0 / M_PI;

// Shortest text that reads back as the same double.
void append_number(std::string& out, double value) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value == 0.0 ? 0.0 : value);
    out += buffer;
}

void append_vector(std::string& out, const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) {
        out += ' ';
        append_number(out, v[i]);
    }
}

const char* channel_name(BvhChannel channel) {
    static constexpr std::array<const char*, 6> names{"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    return names[static_cast<std::size_t>(channel)];
}

class HierarchyWriter {
public:
    HierarchyWriter(const BvhHierarchy& hierarchy, const std::vector<Eigen::Vector3d>& end_sites, std::string& out)
        : hierarchy_(hierarchy), end_sites_(end_sites), out_(out), children_(hierarchy.joints.size()) {
        for (std::size_t j = 1; j < hierarchy.joints.size(); ++j)
            children_[static_cast<std::size_t>(hierarchy.joints[j].parent)].push_back(static_cast<int>(j));
    }

    void write(int joint, int depth) {
        const BvhJoint& j = hierarchy_.joints[static_cast<std::size_t>(joint)];
        const std::string indent(static_cast<std::size_t>(depth) * 2, ' ');
        out_ += indent + (depth == 0 ? "ROOT " : "JOINT ") + j.name + "\n" + indent + "{\n" + indent + "  OFFSET";
        append_vector(out_, j.offset);
        out_ += "\n" + indent + "  CHANNELS " + std::to_string(j.channels.size());
        for (BvhChannel channel : j.channels) out_ += std::string(" ") + channel_name(channel);
        out_ += "\n";
        const std::vector<int>& children = children_[static_cast<std::size_t>(joint)];
        for (int child : children) write(child, depth + 1);
        if (children.empty()) {
            const Eigen::Vector3d site = static_cast<std::size_t>(joint) < end_sites_.size() ? end_sites_[static_cast<std::size_t>(joint)] : j.offset;
            out_ += indent + "  End Site\n" + indent + "  {\n" + indent + "    OFFSET";
            append_vector(out_, site);
            out_ += "\n" + indent + "  }\n";
        }
        out_ += indent + "}\n";
    }

private:
    const BvhHierarchy& hierarchy_;
    const std::vector<Eigen::Vector3d>& end_sites_;
    std::string& out_;
    std::vector<std::vector<int>> children_;
};

// The axes a bone's rotations are applied in: its rotational dofs in order, then the missing axes.
detail::EulerOrder rotation_order(const std::vector<Dof>& dofs) {
    detail::EulerOrder order{};
    std::size_t n = 0;
    for (Dof dof : dofs)
        if (rotation_axis(dof) >= 0) order[n++] = rotation_axis(dof);
    for (int axis = 0; axis < 3; ++axis)
        if (std::find(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(n), axis) == order.begin() + static_cast<std::ptrdiff_t>(n))
            order[n++] = axis;
    return order;
}

BvhChannel rotation_channel(int axis) { return static_cast<BvhChannel>(static_cast<int>(BvhChannel::Xrotation) + axis); }
BvhChannel position_channel(int axis) { return static_cast<BvhChannel>(static_cast<int>(BvhChannel::Xposition) + axis); }

// The bone's `axis` frame C as a rotation: its angles applied in the bone's axis order.
Eigen::Quaterniond axis_frame(const Bone& bone, bool degrees) {
    detail::EulerOrder order{};
    for (int i = 0; i < 3; ++i) {
        const char c = static_cast<char>(bone.axis_order.size() == 3 ? bone.axis_order[static_cast<std::size_t>(i)] : "XYZ"[i]);
        order[static_cast<std::size_t>(i)] = c == 'X' || c == 'x' ? 0 : c == 'Y' || c == 'y' ? 1 : 2;
    }
    const double unit = degrees ? M_PI / 180.0 : 1.0;
    std::array<double, 3> angles{};
    for (int i = 0; i < 3; ++i) angles[static_cast<std::size_t>(i)] = bone.axis[order[static_cast<std::size_t>(i)]] * unit;
    return detail::euler_rotation(order, angles);
}

}  // namespace

std::string bvh_text(const BvhMotion& motion, const std::vector<Eigen::Vector3d>& end_sites) {
    const BvhHierarchy& h = motion.hierarchy;
    if (h.joints.empty()) throw Error("bvh_text: the hierarchy has no joints");
    if (motion.values.cols() != h.channel_count)
        throw Error("bvh_text: expected " + std::to_string(h.channel_count) + " values per frame, found " +
                    std::to_string(motion.values.cols()));
    std::string out = "HIERARCHY\n";
    HierarchyWriter(h, end_sites, out).write(0, 0);
    out += "MOTION\nFrames: " + std::to_string(motion.values.rows()) + "\nFrame Time: ";
    append_number(out, motion.frame_time);
    out += "\n";
    for (Eigen::Index f = 0; f < motion.values.rows(); ++f) {
        for (Eigen::Index c = 0; c < motion.values.cols(); ++c) {
            if (c > 0) out += ' ';
            append_number(out, motion.values(f, c));
        }
        out += '\n';
    }
    return out;
}

std::string amc_as_bvh_text(const Skeleton& skeleton, const AmcMotion& amc, double fps) {
    if (!(fps > 0.0)) throw Error("amc_as_bvh_text: expected a frame rate > 0");
    BvhMotion motion;
    motion.frame_time = 1.0 / fps;
    std::vector<Eigen::Vector3d> end_sites;
    std::vector<detail::EulerOrder> orders;
    std::vector<Eigen::Quaterniond> frames;   // each bone's C
    for (const Bone& bone : skeleton.bones) {
        BvhJoint joint;
        joint.name = bone.name;
        joint.parent = bone.parent;
        if (bone.parent >= 0) {
            const Bone& parent = skeleton.bones[static_cast<std::size_t>(bone.parent)];
            joint.offset = parent.direction * parent.length;
        } else {   // the AMC's root translation is the position itself, so the root's OFFSET is 0
            for (Dof dof : bone.dofs) {
                const int axis = dof == Dof::tx ? 0 : dof == Dof::ty ? 1 : dof == Dof::tz ? 2 : -1;
                if (axis >= 0) joint.channels.push_back(position_channel(axis));
            }
        }
        const detail::EulerOrder order = rotation_order(bone.dofs);
        for (int i = 2; i >= 0; --i) joint.channels.push_back(rotation_channel(order[static_cast<std::size_t>(i)]));
        joint.first_channel = motion.hierarchy.channel_count;
        motion.hierarchy.channel_count += static_cast<int>(joint.channels.size());
        motion.hierarchy.joints.push_back(std::move(joint));
        end_sites.push_back(bone.direction * bone.length);
        orders.push_back(order);
        // The root's `axis` is the order of its orientation angles; its frame is that orientation.
        Bone frame_bone = bone;
        if (bone.parent < 0) frame_bone.axis = skeleton.root_orientation;
        frames.push_back(axis_frame(frame_bone, skeleton.degrees));
    }

    const double unit = amc.degrees ? M_PI / 180.0 : 1.0;
    motion.values.setZero(amc.values.rows(), motion.hierarchy.channel_count);
    std::vector<std::array<double, 3>> previous(skeleton.bones.size(), std::array<double, 3>{0.0, 0.0, 0.0});
    const auto present = [&](std::size_t b) {
        return std::find(amc.bones_present.begin(), amc.bones_present.end(), static_cast<int>(b)) != amc.bones_present.end();
    };
    for (Eigen::Index f = 0; f < amc.values.rows(); ++f) {
        for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
            const Bone& bone = skeleton.bones[b];
            const BvhJoint& joint = motion.hierarchy.joints[b];
            Eigen::Quaterniond m = Eigen::Quaterniond::Identity();
            int next_translation = 0;
            if (present(b)) {
                for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
                    const double value = amc.values(f, amc.offsets[b] + static_cast<Eigen::Index>(d));
                    const int axis = rotation_axis(bone.dofs[d]);
                    if (axis >= 0) m = Eigen::AngleAxisd(value * unit, Eigen::Vector3d::Unit(axis)) * m;
                    else if (bone.parent < 0 && bone.dofs[d] != Dof::l)
                        motion.values(f, joint.first_channel + next_translation++) = value;
                }
            }
            const Eigen::Quaterniond r = frames[b] * m * frames[b].conjugate();
            previous[b] = detail::euler_angles(r, orders[b], previous[b]);
            const int first_rotation = joint.first_channel + static_cast<int>(joint.channels.size()) - 3;
            for (int i = 0; i < 3; ++i)   // listed last-applied first
                motion.values(f, first_rotation + i) = previous[b][static_cast<std::size_t>(2 - i)] * degrees_per_radian;
        }
    }
    return bvh_text(motion, end_sites);
}

}  // namespace mocapseg
