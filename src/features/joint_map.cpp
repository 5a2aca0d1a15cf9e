// SPDX-License-Identifier: MIT
#include "mocapseg/features/joint_map.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/features/extractor.hpp"
#include "detail/text_scan.hpp"
#include "base/line_reader.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <new>
#include <string_view>
#include <utility>
#include <vector>

namespace mocapseg {
namespace {

// The CMU ASF bone names: what a feature joint can be called.
bool is_feature_joint(const std::string& name) {
    static const std::array<const char*, 31> bones{
        "root",      "lhipjoint", "lfemur",    "ltibia",    "lfoot",    "ltoes",    "rhipjoint", "rfemur",
        "rtibia",    "rfoot",     "rtoes",     "lowerback", "upperback", "thorax",   "lowerneck", "upperneck",
        "head",      "lclavicle", "lhumerus",  "lradius",   "lwrist",   "lhand",    "lfingers",  "lthumb",
        "rclavicle", "rhumerus",  "rradius",   "rwrist",    "rhand",    "rfingers", "rthumb"};
    return std::find(bones.begin(), bones.end(), name) != bones.end();
}

// Pairs (feature joint, BVH joint) in skeleton order, so that messages list joints in that order.
using JointPairs = std::vector<std::pair<std::string, std::string>>;

struct BuiltinRig {
    std::string name;
    JointPairs joints;
};

JointPairs identity_pairs(const std::vector<std::string>& joints) {
    JointPairs pairs;
    for (const std::string& joint : joints) pairs.emplace_back(joint, joint);
    return pairs;
}

// The pairs of a rig that names its head and limbs alike (Head, RightArm, RightForeArm, ... LeftLeg)
// and differs in the spine and neck.
JointPairs rig(const char* lowerback, const char* upperback, const char* thorax, const char* lowerneck,
               const char* upperneck) {
    return {{"lowerback", lowerback},   {"upperback", upperback},  {"thorax", thorax},
            {"lowerneck", lowerneck},   {"upperneck", upperneck},  {"head", "Head"},
            {"rhumerus", "RightArm"},   {"rradius", "RightForeArm"}, {"lhumerus", "LeftArm"},
            {"lradius", "LeftForeArm"}, {"rfemur", "RightUpLeg"},  {"rtibia", "RightLeg"},
            {"lfemur", "LeftUpLeg"},    {"ltibia", "LeftLeg"}};
}

const std::vector<BuiltinRig>& builtin_rigs() {
    static const std::vector<BuiltinRig> rigs{
        {"the CMU BVH conversion (cgspeed)", rig("LowerBack", "Spine", "Spine1", "Neck", "Neck1")},
        // Conversions such as amc2bvh keep the ASF bone names.
        {"the ASF bone names", identity_pairs(default_joints())},
        // MotionBuilder's HumanIK naming (also Rokoko, Xsens and Vicon exports for MotionBuilder).
        {"MotionBuilder / HumanIK", rig("Spine", "Spine1", "Spine2", "Neck", "Neck1")},
        // Mixamo ("mixamorig:" prefixes) has one neck bone, which plays both neck joints.
        {"Mixamo", rig("Spine", "Spine1", "Spine2", "Neck", "Neck")},
    };
    return rigs;
}

std::string lowercase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return text;
}

// The hierarchy's joint that is `name`: exactly, else in any case and after any namespace or
// character prefix ("mixamorig:LeftArm", "Character1_LeftArm"); empty when there is none.
std::string find_joint(const BvhHierarchy& hierarchy, const std::string& name) {
    if (hierarchy.find(name) >= 0) return name;
    const std::string wanted = lowercase(name);
    for (const BvhJoint& joint : hierarchy.joints) {
        const std::string have = lowercase(joint.name);
        if (have.size() < wanted.size() || have.compare(have.size() - wanted.size(), wanted.size(), wanted) != 0) continue;
        const std::size_t before = have.size() - wanted.size();
        if (before == 0 || std::string_view(":_|. ").find(have[before - 1]) != std::string_view::npos) return joint.name;
    }
    return {};
}

// The rig's pairs with the hierarchy's own spelling of each name, and the names not found.
JointPairs matched(const BvhHierarchy& hierarchy, const JointPairs& joints, std::vector<std::string>& missing) {
    JointPairs found;
    for (const auto& entry : joints) {
        const std::string joint = find_joint(hierarchy, entry.second);
        if (joint.empty()) missing.push_back(entry.second);
        else found.emplace_back(entry.first, joint);
    }
    return found;
}

std::string joined(const std::vector<std::string>& names) {
    std::string list;
    for (const std::string& name : names) list += (list.empty() ? "" : ", ") + text::shown(name);
    return list;
}

}  // namespace

BvhJointMap builtin_bvh_joint_map(const BvhHierarchy& hierarchy, const std::string& source) {
    const BuiltinRig* closest = nullptr;
    std::vector<std::string> closest_missing;
    for (const BuiltinRig& rig : builtin_rigs()) {
        std::vector<std::string> missing;
        const JointPairs found = matched(hierarchy, rig.joints, missing);
        if (missing.empty()) return BvhJointMap(found.begin(), found.end());
        if (!closest || missing.size() < closest_missing.size()) {
            closest = &rig;
            closest_missing = std::move(missing);
        }
    }
    std::vector<std::string> names;
    for (const BvhJoint& joint : hierarchy.joints) names.push_back(joint.name);
    throw Error(source, "no built-in BVH joint map fits this hierarchy: the closest, " + closest->name +
                            ", needs joints not found: " + joined(closest_missing) + "; this file's joints are " +
                            joined(names) + "; name a joint map file with option 'joint_map' (lines 'feature_joint bvh_joint')");
}

namespace {

BvhJointMap read_joint_map_lines(const std::string& path) {
    base::LineReader lines(path, "joint map file");
    BvhJointMap map;
    std::string_view line;
    std::vector<std::string_view> names;
    while (lines.next(line)) {
        const long line_number = lines.line_number();
        text::split_tokens(line.substr(0, line.find('#')), names);
        if (names.empty()) continue;
        if (names.size() != 2)
            throw Error(path, line_number,
                        "expected 'feature_joint bvh_joint', found " + std::to_string(names.size()) + " names");
        const std::string feature(names[0]);
        if (!is_feature_joint(feature))
            throw Error(path, line_number,
                        "unknown feature joint " + text::in_quotes(feature) + ", expected an ASF bone name such as lowerback or rhumerus");
        const auto [entry, inserted] = map.emplace(feature, std::string(names[1]));
        if (!inserted)
            throw Error(path, line_number,
                        "feature joint " + text::in_quotes(feature) + " is mapped twice (already to " + text::in_quotes(entry->second) + ")");
    }
    if (map.empty()) throw Error(path, "no 'feature_joint bvh_joint' lines in the joint map");
    return map;
}

}  // namespace

BvhJointMap read_bvh_joint_map(const std::string& path) {
    try {
        return read_joint_map_lines(path);
    } catch (const std::bad_alloc&) {   // say which file, rather than abort or print "std::bad_alloc"
        throw Error(path, "out of memory reading the joint map file");
    }
}

}  // namespace mocapseg
