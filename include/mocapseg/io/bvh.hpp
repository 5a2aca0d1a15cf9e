#pragma once
// Reader for Biovision hierarchy files (BVH): HIERARCHY (joints, offsets, CHANNELS in any order)
// and MOTION (Frames, Frame Time), streaming like the AMC reader.
//
//   mocapseg::BvhReader reader("take.bvh");
//   const mocapseg::BvhHierarchy& h = reader.hierarchy();
//   std::vector<double> values;                 // h.channel_count values per frame
//   while (reader.next(values)) { ... }
//   double fps = 1.0 / reader.frame_time();
//
// Malformed input (bad nesting, unknown channel, a motion line whose value count differs from the
// channel count, non-finite numbers, fewer or more frames than `Frames:` declares) throws
// mocapseg::Error naming the file and line.
#include <Eigen/Core>

#include <map>
#include <memory>
#include <string>
#include <vector>

namespace mocapseg {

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

class BvhReader {
public:
    explicit BvhReader(const std::string& path);   // reads HIERARCHY and the MOTION header
    ~BvhReader();
    BvhReader(BvhReader&&) noexcept;
    BvhReader& operator=(BvhReader&&) noexcept;

    const BvhHierarchy& hierarchy() const;
    long frame_count() const;          // as declared by `Frames:`
    double frame_time() const;         // seconds, from `Frame Time:`
    const std::string& path() const;

    /// Reads the next motion line into `values` (resized to channel_count); false after the last.
    bool next(std::vector<double>& values);

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

struct BvhMotion {
    BvhHierarchy hierarchy;
    double frame_time = 1.0 / 120.0;
    Eigen::MatrixXd values;            // frames x channel_count
};

/// Convenience: reads the whole file at `path`.
BvhMotion read_bvh(const std::string& path);

/// Feature joint name (e.g. "rhumerus") -> BVH joint name (e.g. "RightArm").
using BvhJointMap = std::map<std::string, std::string>;

/// The built-in map for the common CMU-derived rigs (the CMU BVH conversions, e.g. Hips / LowerBack /
/// Spine / Spine1 / Neck / Neck1 / Head / RightArm / RightForeArm / RightUpLeg / RightLeg ...),
/// choosing the one whose names all occur in `hierarchy`. Throws mocapseg::Error (naming `source`)
/// when none fits, saying to pass a joint map.
BvhJointMap builtin_bvh_joint_map(const BvhHierarchy& hierarchy, const std::string& source);

/// Reads a user joint map: one `feature_joint bvh_joint` pair per line, `#` comments allowed.
BvhJointMap read_bvh_joint_map(const std::string& path);

}  // namespace mocapseg
