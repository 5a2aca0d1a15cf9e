// SPDX-License-Identifier: MIT
// The scene reader (FBX, glTF, Collada through Assimp) on glTF files written here by hand, with
// rotations chosen in BVH terms, so that what the reader must give back is known independently.
#include "cli_run.hpp"
#include "test_support.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/features/extractor.hpp"
#include "mocapseg/io/motion_format.hpp"
#include "mocapseg/io/scene.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

namespace fs = std::filesystem;
using Quaternion = Eigen::Quaterniond;

namespace {

constexpr double deg = M_PI / 180.0;

Quaternion about(int axis, double degrees) { return Quaternion(Eigen::AngleAxisd(degrees * deg, Eigen::Vector3d::Unit(axis))); }

std::string base64(const std::string& bytes) {
    static const char* digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string out;
    for (std::size_t i = 0; i < bytes.size(); i += 3) {
        std::uint32_t n = static_cast<unsigned char>(bytes[i]) << 16;
        if (i + 1 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 1]) << 8;
        if (i + 2 < bytes.size()) n |= static_cast<unsigned char>(bytes[i + 2]);
        out += digits[(n >> 18) & 63];
        out += digits[(n >> 12) & 63];
        out += i + 1 < bytes.size() ? digits[(n >> 6) & 63] : '=';
        out += i + 2 < bytes.size() ? digits[n & 63] : '=';
    }
    return out;
}

std::string number(double v) {
    char buffer[40];
    std::snprintf(buffer, sizeof buffer, "%.9g", v);
    return buffer;
}

// A glTF 2.0 file with nodes (name, parent, rest rotation, rest translation) and animations whose
// channels key a node's rotation (or translation) at given times, all in one embedded buffer.
class Gltf {
public:
    int node(const std::string& name, int parent, const Quaternion& rest, const Eigen::Vector3d& at = Eigen::Vector3d::Zero(),
             double scale = 1.0) {
        nodes_.push_back({name, parent, rest, at, scale});
        return static_cast<int>(nodes_.size()) - 1;
    }
    int animation(const std::string& name) {
        animations_.push_back({name, {}});
        return static_cast<int>(animations_.size()) - 1;
    }
    void rotation_keys(int animation, int node, const std::vector<double>& times, const std::vector<Quaternion>& keys) {
        std::vector<float> values;
        for (const Quaternion& q : keys)
            for (double v : {q.x(), q.y(), q.z(), q.w()}) values.push_back(static_cast<float>(v));
        add_channel(animation, node, times, values, "rotation", "VEC4");
    }
    void translation_keys(int animation, int node, const std::vector<double>& times, const std::vector<Eigen::Vector3d>& keys) {
        std::vector<float> values;
        for (const Eigen::Vector3d& p : keys)
            for (int i = 0; i < 3; ++i) values.push_back(static_cast<float>(p[i]));
        add_channel(animation, node, times, values, "translation", "VEC3");
    }

    std::string text() const {
        std::string nodes;
        std::string roots;
        for (std::size_t n = 0; n < nodes_.size(); ++n) {
            const Node& node = nodes_[n];
            std::string children;
            for (std::size_t c = 0; c < nodes_.size(); ++c)
                if (nodes_[c].parent == static_cast<int>(n)) children += (children.empty() ? "" : ",") + std::to_string(c);
            if (node.parent < 0) roots += (roots.empty() ? "" : ",") + std::to_string(n);
            const Quaternion& q = node.rest;
            nodes += std::string(n ? "," : "") + "{\"name\":\"" + node.name + "\",\"rotation\":[" + number(q.x()) + "," +
                     number(q.y()) + "," + number(q.z()) + "," + number(q.w()) + "],\"translation\":[" + number(node.at.x()) +
                     "," + number(node.at.y()) + "," + number(node.at.z()) + "],\"scale\":[" + number(node.scale) + "," +
                     number(node.scale) + "," + number(node.scale) + "]" + (children.empty() ? "" : ",\"children\":[" + children + "]") + "}";
        }
        std::string views, accessors, animations;
        for (std::size_t a = 0; a < accessors_.size(); ++a) {
            const Accessor& x = accessors_[a];
            views += std::string(a ? "," : "") + "{\"buffer\":0,\"byteOffset\":" + std::to_string(x.offset) +
                     ",\"byteLength\":" + std::to_string(x.bytes) + "}";
            accessors += std::string(a ? "," : "") + "{\"bufferView\":" + std::to_string(a) + ",\"componentType\":" +
                         std::to_string(x.component) + ",\"count\":" +
                         std::to_string(x.count) + ",\"type\":\"" + x.type + "\"" + x.bounds + "}";
        }
        for (std::size_t a = 0; a < animations_.size(); ++a) {
            std::string samplers, channels;
            for (std::size_t c = 0; c < animations_[a].channels.size(); ++c) {
                const Channel& ch = animations_[a].channels[c];
                samplers += std::string(c ? "," : "") + "{\"input\":" + std::to_string(ch.input) + ",\"output\":" +
                            std::to_string(ch.output) + ",\"interpolation\":\"LINEAR\"}";
                channels += std::string(c ? "," : "") + "{\"sampler\":" + std::to_string(c) + ",\"target\":{\"node\":" +
                            std::to_string(ch.node) + ",\"path\":\"" + ch.path + "\"}}";
            }
            animations += std::string(a ? "," : "") + "{\"name\":\"" + animations_[a].name + "\",\"samplers\":[" + samplers +
                          "],\"channels\":[" + channels + "]}";
        }
        if (!skin_.empty()) {   // the skinned mesh's node, a root of its own
            roots += (roots.empty() ? "" : ",") + std::to_string(nodes_.size());
            nodes += std::string(nodes_.empty() ? "" : ",") + "{\"name\":\"Body\",\"mesh\":0,\"skin\":0}";
        }
        std::string text = "{\"asset\":{\"version\":\"2.0\"},\"scene\":0,\"scenes\":[{\"nodes\":[" + roots + "]}],\"nodes\":[" + nodes + "]";
        if (!skin_.empty()) text += skin_;
        if (!buffer_.empty())
            text += ",\"buffers\":[{\"byteLength\":" + std::to_string(buffer_.size()) +
                    ",\"uri\":\"data:application/octet-stream;base64," + base64(buffer_) + "\"}],\"bufferViews\":[" + views +
                    "],\"accessors\":[" + accessors + "]";
        if (!animations.empty()) text += ",\"animations\":[" + animations + "]";
        return text + "}";
    }

    // A mesh skinned to `joints`, whose bind pose is given by their world `binds` (the rest pose a
    // file's skin records, whatever pose its nodes' own transforms store): one vertex on each joint.
    void skin(const std::vector<int>& joints, const std::vector<Eigen::Affine3d>& binds) {
        std::vector<float> positions, weights, inverse_binds;
        std::string joint_bytes;
        for (std::size_t j = 0; j < joints.size(); ++j) {
            const Eigen::Vector3d at = binds[j].translation();
            for (int i = 0; i < 3; ++i) positions.push_back(static_cast<float>(at[i]));
            for (int i = 0; i < 4; ++i) weights.push_back(i == 0 ? 1.0f : 0.0f);
            joint_bytes += std::string{static_cast<char>(j), 0, 0, 0};
            const Eigen::Matrix4d inverse = binds[j].inverse().matrix();
            for (int c = 0; c < 4; ++c)   // column-major, as glTF stores matrices
                for (int r = 0; r < 4; ++r) inverse_binds.push_back(static_cast<float>(inverse(r, c)));
        }
        Eigen::Vector3f low = Eigen::Vector3f::Constant(1e30f), high = -low;
        for (std::size_t v = 0; v < joints.size(); ++v)
            for (int i = 0; i < 3; ++i) {
                low[i] = std::min(low[i], positions[3 * v + static_cast<std::size_t>(i)]);
                high[i] = std::max(high[i], positions[3 * v + static_cast<std::size_t>(i)]);
            }
        const std::size_t count = joints.size();
        const std::size_t position = add_accessor(positions, count, "VEC3", ",\"min\":[" + number(low.x()) + "," + number(low.y()) + "," +
                                                  number(low.z()) + "],\"max\":[" + number(high.x()) + "," + number(high.y()) + "," + number(high.z()) + "]");
        const std::size_t weight = add_accessor(weights, count, "VEC4", "");
        const std::size_t joint = add_bytes(joint_bytes, count, "VEC4", 5121);
        const std::size_t inverse = add_accessor(inverse_binds, count, "MAT4", "");
        std::string list;
        for (int j : joints) list += (list.empty() ? "" : ",") + std::to_string(j);
        skin_ = ",\"meshes\":[{\"primitives\":[{\"attributes\":{\"POSITION\":" + std::to_string(position) + ",\"JOINTS_0\":" +
                std::to_string(joint) + ",\"WEIGHTS_0\":" + std::to_string(weight) + "},\"mode\":0}]}],\"skins\":[{\"joints\":[" + list +
                "],\"inverseBindMatrices\":" + std::to_string(inverse) + "}]";
    }

    std::string write(const std::string& name) const {
        const fs::path path = cli_run::scratch("scene-" + name) / (name + ".gltf");
        std::ofstream(path, std::ios::binary) << text();
        return path.string();
    }

private:
    struct Node {
        std::string name;
        int parent;
        Quaternion rest;
        Eigen::Vector3d at;
        double scale;
    };
    struct Accessor {
        std::size_t offset, bytes, count;
        std::string type, bounds;
        int component = 5126;   // float; 5121 unsigned byte
    };
    struct Channel {
        int node;
        std::size_t input, output;
        std::string path;
    };
    struct Animation {
        std::string name;
        std::vector<Channel> channels;
    };

    std::size_t add_bytes(const std::string& bytes, std::size_t count, const std::string& type, int component, const std::string& bounds = "") {
        while (buffer_.size() % 4) buffer_ += '\0';   // accessors start on a multiple of their component size
        const std::size_t offset = buffer_.size();
        buffer_ += bytes;
        accessors_.push_back({offset, bytes.size(), count, type, bounds, component});
        return accessors_.size() - 1;
    }
    std::size_t add_accessor(const std::vector<float>& values, std::size_t count, const std::string& type, const std::string& bounds) {
        return add_bytes(std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float)), count, type, 5126, bounds);
    }
    void add_channel(int animation, int node, const std::vector<double>& times, const std::vector<float>& values,
                     const std::string& path, const std::string& type) {
        const std::vector<float> t(times.begin(), times.end());
        const std::size_t input = add_accessor(t, t.size(), "SCALAR", ",\"min\":[" + number(t.front()) + "],\"max\":[" + number(t.back()) + "]");
        const std::size_t output = add_accessor(values, times.size(), type, "");
        animations_[static_cast<std::size_t>(animation)].channels.push_back({node, input, output, path});
    }

    std::vector<Node> nodes_;
    std::vector<Animation> animations_;
    std::vector<Accessor> accessors_;
    std::string buffer_;
    std::string skin_;   // the meshes and skins of the JSON, when skin() was called
};

// A three-joint chain animated as BVH joints would be: each joint's rotation R_j(t) relative to a
// rest pose aligned with its parent, under bone rest orientations B_j (as Blender gives bones) and a
// scene convention `axes` with a unit `scale` in the armature node. The nodes' transforms follow from
// the world poses C W_j(t) B_j, W_j = W_parent R_j.
struct Chain {
    std::vector<double> times{0.0, 0.1, 0.2, 0.3};
    std::vector<std::vector<Quaternion>> bvh;   // [joint][key]: R_j
    std::vector<Quaternion> bones{about(2, 30) * about(0, 10), about(1, 45), about(0, -70) * about(2, 15)};

    Chain() {
        bvh.resize(3);
        for (std::size_t k = 0; k < times.size(); ++k) {
            const double s = static_cast<double>(k);
            bvh[0].push_back(about(1, 20 * s) * about(0, 5 * s));
            bvh[1].push_back(about(2, -15 * s) * about(0, 25 * s));
            bvh[2].push_back(about(0, 40 * s) * about(1, -10 * s) * about(2, 7 * s));
        }
    }

    // The rest local rotation of joint j, B_parent^-1 B_j, and its local rotation in key k, B_parent^-1 R_j B_j.
    Quaternion rest_local(std::size_t j) const { return parent_bone(j).conjugate() * bones[j]; }
    Quaternion key_local(std::size_t j, std::size_t k) const { return parent_bone(j).conjugate() * bvh[j][k] * bones[j]; }
    Quaternion parent_bone(std::size_t j) const { return j == 0 ? Quaternion::Identity() : bones[j - 1]; }

    // As gltf() with an identity armature, but each joint node's own transform is the pose of key
    // `stored` (as Blender's FBX export writes a bone's node), and a skinned mesh records the rest pose.
    Gltf posed_with_skin(std::size_t stored) const {
        Gltf g;
        const int armature = g.node("Armature", -1, Quaternion::Identity());
        const char* names[] = {"Hips", "Spine", "Head"};
        int parent = armature;
        std::vector<int> nodes;
        std::vector<Eigen::Affine3d> binds;
        Eigen::Affine3d rest = Eigen::Affine3d::Identity();
        for (std::size_t j = 0; j < 3; ++j) {
            parent = g.node(names[j], parent, key_local(j, stored), Eigen::Vector3d(0, 1, 0));
            nodes.push_back(parent);
            rest = rest * Eigen::Translation3d(0, 1, 0) * rest_local(j);
            binds.push_back(rest);
        }
        const int animation = g.animation("walk");
        for (std::size_t j = 0; j < 3; ++j) {
            std::vector<Quaternion> locals;
            for (std::size_t k = 0; k < times.size(); ++k) locals.push_back(key_local(j, k));
            g.rotation_keys(animation, nodes[j], times, locals);
        }
        g.skin(nodes, binds);
        return g;
    }

    Gltf gltf(const Quaternion& axes, double scale) const {
        Gltf g;
        const int armature = g.node("Armature", -1, axes, Eigen::Vector3d(1, 2, 3), scale);
        const char* names[] = {"Hips", "Spine", "Head"};
        int parent = armature;
        std::vector<int> nodes;
        for (int j = 0; j < 3; ++j) {
            // rest local = B_parent^-1 B_j (B of the armature is the identity)
            const Quaternion parent_bone = j == 0 ? Quaternion::Identity() : bones[static_cast<std::size_t>(j - 1)];
            parent = g.node(names[j], parent, parent_bone.conjugate() * bones[static_cast<std::size_t>(j)], Eigen::Vector3d(0, 1, 0));
            nodes.push_back(parent);
        }
        const int animation = g.animation("walk");
        for (int j = 0; j < 3; ++j) {
            const Quaternion parent_bone = j == 0 ? Quaternion::Identity() : bones[static_cast<std::size_t>(j - 1)];
            std::vector<Quaternion> locals;   // B_parent^-1 R_j B_j
            for (const Quaternion& r : bvh[static_cast<std::size_t>(j)]) locals.push_back(parent_bone.conjugate() * r * bones[static_cast<std::size_t>(j)]);
            g.rotation_keys(animation, nodes[static_cast<std::size_t>(j)], times, locals);
        }
        return g;
    }
};

// An armature node with a Hips joint and its Spine child, all at rest unrotated: (hips, spine).
std::pair<int, int> two_joints(Gltf& g) {
    const int top = g.node("Armature", -1, Quaternion::Identity());
    const int hips = g.node("Hips", top, Quaternion::Identity());
    return {hips, g.node("Spine", hips, Quaternion::Identity())};
}

// A scene of two_joints() whose animation `name` turns Hips about z and Spine about x by the angles
// (degrees) at the times (seconds) given; the path of the file written.
std::string turning(const std::string& name, const std::vector<double>& hips_times, const std::vector<double>& hips_z,
                    const std::vector<double>& spine_times, const std::vector<double>& spine_x) {
    Gltf g;
    const auto [hips, spine] = two_joints(g);
    const int animation = g.animation(name);
    std::vector<Quaternion> hips_keys, spine_keys;
    for (double angle : hips_z) hips_keys.push_back(about(2, angle));
    for (double angle : spine_x) spine_keys.push_back(about(0, angle));
    g.rotation_keys(animation, hips, hips_times, hips_keys);
    g.rotation_keys(animation, spine, spine_times, spine_keys);
    return g.write(name);
}

// The rotation of joint `j` in frame `f` of a motion read from a scene (channels Zrotation Xrotation Yrotation).
Quaternion joint_rotation(const mocapseg::BvhMotion& motion, Eigen::Index f, int j) {
    const mocapseg::BvhJoint& joint = motion.hierarchy.joints[static_cast<std::size_t>(j)];
    REQUIRE(joint.channels == std::vector<mocapseg::BvhChannel>{mocapseg::BvhChannel::Zrotation, mocapseg::BvhChannel::Xrotation,
                                                                  mocapseg::BvhChannel::Yrotation});
    const double angles[3] = {motion.values(f, joint.first_channel + 2), motion.values(f, joint.first_channel + 1),
                              motion.values(f, joint.first_channel)};
    return mocapseg::quaternion_from_euler({1, 0, 2}, angles, true);
}

bool same_rotation(const Quaternion& a, const Quaternion& b, double tolerance) {
    return std::abs(std::abs(a.normalized().dot(b.normalized())) - 1.0) < tolerance;
}

// Every frame of the chain's three joints (motion joints 1..3) reads as the BVH rotation that made it.
void check_rotations(const mocapseg::BvhMotion& motion, const Chain& chain, double tolerance) {
    REQUIRE(motion.values.rows() == static_cast<Eigen::Index>(chain.times.size()));
    for (Eigen::Index f = 0; f < motion.values.rows(); ++f)
        for (int j = 0; j < 3; ++j) {
            INFO("frame " << f << " joint " << j);
            CHECK(same_rotation(joint_rotation(motion, f, j + 1), chain.bvh[static_cast<std::size_t>(j)][static_cast<std::size_t>(f)], tolerance));
        }
}

std::string error_of(const std::string& path, const mocapseg::SceneOptions& options = {}) {
    try {
        mocapseg::read_scene_motion(path, options);
    } catch (const mocapseg::Error& e) {
        CHECK(std::string(e.what()).find('\n') == std::string::npos);
        CHECK(e.file() == path);
        return e.what();
    }
    FAIL("no error reading " << path);
    return {};
}

}  // namespace

TEST_CASE("scene files are recognised by extension, in any case") {
    CHECK(mocapseg::motion_format("walk.FBX") == mocapseg::MotionFormat::scene);
    CHECK(mocapseg::motion_format("walk.gltf") == mocapseg::MotionFormat::scene);
    CHECK(mocapseg::motion_format("walk.glb") == mocapseg::MotionFormat::scene);
    CHECK(mocapseg::motion_format("walk.dae") == mocapseg::MotionFormat::scene);
    CHECK(mocapseg::motion_format("walk.md5anim") == mocapseg::MotionFormat::scene);
    // Assimp claims these too, but they carry no skeletal animation (and .xml is also ELAN's).
    CHECK_FALSE(mocapseg::motion_format("walk.xml"));
    CHECK_FALSE(mocapseg::motion_format("walk.raw"));
    CHECK(mocapseg::motion_format("walk.bvh") == mocapseg::MotionFormat::bvh);
    CHECK_FALSE(mocapseg::motion_format("walk.txt"));
}

TEST_CASE("a scene joint reads as the BVH rotation that made it, whatever the bones' rest orientations") {
    REQUIRE(mocapseg::scene_reader_available());
    const Chain chain;
    const std::string path = chain.gltf(Quaternion::Identity(), 1.0).write("chain");
    const mocapseg::BvhMotion motion = mocapseg::read_scene_motion(path);
    REQUIRE(motion.hierarchy.joints.size() == 4);   // the armature node, then Hips, Spine, Head
    CHECK(motion.hierarchy.joints[1].name == "Hips");
    CHECK(motion.hierarchy.joints[3].name == "Head");
    CHECK(motion.hierarchy.joints[3].parent == 2);
    CHECK(motion.frame_time == Approx(0.1));        // keys 0.1 s apart: 10 fps
    check_rotations(motion, chain, 1e-10);
}

TEST_CASE("a skinned scene's joints read from the skin's bind pose, whatever pose the nodes store") {
    const Chain chain;
    for (std::size_t stored : {std::size_t{1}, std::size_t{3}}) {
        INFO("nodes store the pose of key " << stored);
        const mocapseg::BvhMotion motion = mocapseg::read_scene_motion(chain.posed_with_skin(stored).write("skin-" + std::to_string(stored)));
        REQUIRE(motion.hierarchy.joints.size() == 4);
        check_rotations(motion, chain, 1e-9);   // the bind matrices are 32-bit floats too
    }
}

TEST_CASE("a scene in memory reads as the same scene in a file, given its format") {
    const Chain chain;
    const Gltf g = chain.gltf(Quaternion::Identity(), 1.0);
    const mocapseg::BvhMotion file = mocapseg::read_scene_motion(g.write("memory"));
    const mocapseg::BvhMotion memory = mocapseg::read_scene_motion_bytes(g.text(), "gltf", "walk.gltf");
    REQUIRE(memory.values.rows() == file.values.rows());
    CHECK(memory.values == file.values);
    try {
        mocapseg::read_scene_motion_bytes(g.text(), "obj", "walk");
        FAIL("a format that is no scene format");
    } catch (const mocapseg::OptionError& e) {
        CHECK_THAT(e.what(), Catch::Contains("walk: ") && Catch::Contains("\"fbx\", \"gltf\", \"glb\" or \"dae\", found 'obj'"));
    }
    try {
        mocapseg::read_scene_motion_bytes(g.text().substr(0, 200), "gltf", "walk.gltf");
        FAIL("a truncated scene");
    } catch (const mocapseg::Error& e) {
        CHECK_THAT(e.what(), Catch::StartsWith("walk.gltf: Assimp cannot read this file"));
    }
    CHECK_THROWS_WITH(mocapseg::read_scene_motion_bytes("", "glb", "empty.glb"), Catch::Contains("empty.glb: empty file"));
}

TEST_CASE("a scene's axis convention and unit scale do not change its joint rotations") {
    const Chain chain;
    const mocapseg::BvhMotion y_up = mocapseg::read_scene_motion(chain.gltf(Quaternion::Identity(), 1.0).write("y-up"));
    // Z up in metres against Y up in centimetres: a quarter turn about x and a scale of 100.
    const mocapseg::BvhMotion z_up = mocapseg::read_scene_motion(chain.gltf(about(0, -90), 100.0).write("z-up"));
    REQUIRE(y_up.values.rows() == z_up.values.rows());
    for (Eigen::Index f = 0; f < y_up.values.rows(); ++f)
        for (int j = 1; j < 4; ++j) CHECK(same_rotation(joint_rotation(y_up, f, j), joint_rotation(z_up, f, j), 1e-10));
}

TEST_CASE("a scene is sampled at its keys' rate, and --fps resamples it by slerp between keys") {
    const std::string path = turning("slerp", {0.0, 0.5, 1.0}, {0, 60, 90}, {0.0, 0.5, 1.0}, {0, 0, 30});

    const mocapseg::BvhMotion keys = mocapseg::read_scene_motion(path);
    CHECK(keys.frame_time == Approx(0.5));
    REQUIRE(keys.values.rows() == 3);
    CHECK(same_rotation(joint_rotation(keys, 1, 1), about(2, 60), 1e-10));

    const mocapseg::BvhMotion resampled = mocapseg::read_scene_motion(path, {"", 4.0});
    CHECK(resampled.frame_time == Approx(0.25));
    REQUIRE(resampled.values.rows() == 5);
    // Halfway between the keys of one axis, slerp gives half the angle.
    CHECK(same_rotation(joint_rotation(resampled, 1, 1), about(2, 30), 1e-6));
    CHECK(same_rotation(joint_rotation(resampled, 3, 1), about(2, 75), 1e-6));
    CHECK(same_rotation(joint_rotation(resampled, 3, 2), about(0, 15), 1e-6));
    CHECK(same_rotation(joint_rotation(resampled, 4, 2), about(0, 30), 1e-6));
}

TEST_CASE("a scene whose keys are not uniform needs --fps, which reads it") {
    const std::string path = turning("uneven", {0.0, 0.1, 0.25}, {0, 10, 20}, {0.0, 0.1, 0.25}, {0, 10, 20});
    const std::string error = error_of(path);
    CHECK_THAT(error, Catch::Contains("not uniform") && Catch::Contains("0.15 s apart") && Catch::Contains("option 'fps'"));
    const mocapseg::BvhMotion motion = mocapseg::read_scene_motion(path, {"", 20.0});
    CHECK(motion.values.rows() == 6);
    CHECK(same_rotation(joint_rotation(motion, 5, 1), about(2, 20), 1e-6));
}

TEST_CASE("a scene's animations are listed, and one is chosen by name or index") {
    Gltf g;
    const auto [hips, spine] = two_joints(g);
    for (const char* name : {"walk", "run"}) {
        const int a = g.animation(name);
        const double end = std::string(name) == "walk" ? 1.0 : 2.0;
        g.rotation_keys(a, hips, {0.0, end}, {about(2, 0), about(2, 10)});
        g.rotation_keys(a, spine, {0.0, end}, {about(0, 0), about(0, 10)});
    }
    const std::string path = g.write("two");
    const std::vector<mocapseg::SceneAnimation> list = mocapseg::read_scene(path);
    REQUIRE(list.size() == 2);
    CHECK(list[0].name == "walk");
    CHECK(list[1].name == "run");
    CHECK(list[1].index == 1);
    CHECK(list[0].duration == Approx(1.0));
    CHECK(list[1].duration == Approx(2.0));
    CHECK(list[1].keys == 2);
    CHECK(list[1].channels == 2);

    try {
        mocapseg::read_scene_motion(path);
        FAIL("two animations and none chosen");
    } catch (const mocapseg::OptionError& e) {
        CHECK_THAT(e.what(), Catch::Contains("option 'animation'") && Catch::Contains("0 'walk' (1.00 s, 2 keys)") &&
                                 Catch::Contains("1 'run' (2.00 s, 2 keys)"));
    }
    CHECK(mocapseg::read_scene_motion(path, {"run", 0.0}).frame_time == Approx(2.0));
    CHECK(mocapseg::read_scene_motion(path, {"1", 0.0}).frame_time == Approx(2.0));
    CHECK(mocapseg::read_scene_motion(path, {"0", 0.0}).frame_time == Approx(1.0));
    CHECK_THROWS_AS(mocapseg::read_scene_motion(path, {"2", 0.0}), mocapseg::OptionError);
    CHECK_THROWS_AS(mocapseg::read_scene_motion(path, {"jump", 0.0}), mocapseg::OptionError);
}

TEST_CASE("a scene without animation, without a skeleton, or moved only by translation is refused") {
    Gltf still;
    const int top = still.node("Armature", -1, Quaternion::Identity());
    still.node("Hips", top, Quaternion::Identity());
    CHECK_THAT(error_of(still.write("still")), Catch::Contains("no animation"));

    Gltf cube;
    const int box = cube.node("Cube", -1, Quaternion::Identity());
    cube.rotation_keys(cube.animation("spin"), box, {0.0, 1.0}, {about(2, 0), about(2, 90)});
    CHECK_THAT(error_of(cube.write("cube")), Catch::Contains("no skeleton"));

    Gltf markers;
    const auto [hips, spine] = two_joints(markers);
    const int a = markers.animation("markers");
    markers.translation_keys(a, hips, {0.0, 1.0}, {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0)});
    markers.translation_keys(a, spine, {0.0, 1.0}, {Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, 2, 0)});
    CHECK_THAT(error_of(markers.write("translation")), Catch::Contains("moves its joints only by translation (2 joints"));
}

TEST_CASE("a corrupt, truncated or too large scene file is one error naming it") {
    const fs::path dir = cli_run::scratch("scene-bad");
    const std::string garbage = (dir / "garbage.fbx").string();
    std::ofstream(garbage, std::ios::binary) << std::string("Kaydara FBX Binary  \0\x1a\0", 23) << std::string(200, '\x7f');
    CHECK_THAT(error_of(garbage), Catch::Contains("Assimp cannot read this file"));

    const Chain chain;
    const std::string text = chain.gltf(Quaternion::Identity(), 1.0).text();
    const std::string truncated = (dir / "truncated.gltf").string();
    std::ofstream(truncated, std::ios::binary) << text.substr(0, text.size() / 2);
    CHECK_THAT(error_of(truncated), Catch::Contains("Assimp cannot read this file"));

    const std::string empty = (dir / "empty.glb").string();
    std::ofstream(empty, std::ios::binary).flush();
    CHECK_THAT(error_of(empty), Catch::Contains("empty file"));

    // A sparse file one byte over the limit: refused by its size, before anything is loaded.
    const std::string huge = (dir / "huge.fbx").string();
    std::ofstream(huge, std::ios::binary).flush();
    fs::resize_file(huge, mocapseg::max_scene_file_bytes + 1);
    CHECK_THAT(error_of(huge), Catch::Contains("more than the 512.0 MiB"));

    CHECK_THAT(error_of((dir / "absent.glb").string()), Catch::Contains("no such file"));
}

TEST_CASE("an import that takes longer than its time limit fails that file alone") {
    // Large enough (some 16 MB) that Assimp cannot import it before the caller starts waiting, even
    // when the caller is descheduled for a while on a busy machine.
    std::vector<double> times, angles;
    for (int k = 0; k < 300000; ++k) {
        times.push_back(k / 1000.0);
        angles.push_back(k * 0.001);
    }
    const std::string path = turning("slow", times, angles, {0.0, 1.0}, {0, 10});
    mocapseg::SceneOptions hurried;
    hurried.import_seconds = 1e-9;
    CHECK_THAT(error_of(path, hurried), Catch::Contains("Assimp took longer than 1e-09 s"));
    hurried.import_seconds = -1;
    CHECK_THROWS_AS(mocapseg::read_scene_motion(path, hurried), mocapseg::OptionError);
    // The abandoned import runs on by itself; the next read of the file is whole.
    CHECK(mocapseg::read_scene_motion(path).values.rows() == 300000);
}

TEST_CASE("keys a microsecond apart, or more frames than the limit, are refused") {
    const std::string dense = turning("dense", {0.0, 1e-7, 2e-7}, {0, 10, 20}, {0.0, 1e-7, 2e-7}, {0, 10, 20});
    CHECK_THAT(error_of(dense), Catch::Contains("1e-07 s apart, more than 1e+06 frames per second") && Catch::Contains("option 'fps'"));
    const std::string path = turning("limit", {0.0, 0.1, 0.2}, {0, 10, 20}, {0.0, 0.1, 0.2}, {0, 10, 20});
    mocapseg::SceneOptions limited;
    limited.max_frames = 3;
    CHECK(mocapseg::read_scene_motion(path, limited).values.rows() == 3);
    limited.max_frames = 2;
    CHECK_THAT(error_of(path, limited), Catch::Contains("0.2 s long, more than 2 frames at 10 fps"));
    limited.max_frames = 0;
    CHECK_THROWS_AS(mocapseg::read_scene_motion(path, limited), mocapseg::OptionError);
}

TEST_CASE("rotation keys out of time order are refused") {
    const std::string path = turning("backwards", {0.0, 0.2, 0.1}, {0, 10, 20}, {0.0, 0.1, 0.2}, {0, 10, 20});
    CHECK_THAT(error_of(path, {"", 10.0}), Catch::Contains("expected increasing times"));
}

TEST_CASE("mocapseg-cli: a scene's animation not chosen, or chosen wrongly, is a usage error (exit 2)") {
    Gltf g;
    const auto [hips, spine] = two_joints(g);
    for (const char* name : {"walk", "run"}) {
        const int a = g.animation(name);
        g.rotation_keys(a, hips, {0.0, 1.0}, {about(2, 0), about(2, 10)});
        g.rotation_keys(a, spine, {0.0, 1.0}, {about(0, 0), about(0, 10)});
    }
    const std::string path = g.write("cli-two");
    const std::string bvh = (cli_run::scratch("cli-two-out") / "two.bvh").string();
    // Not chosen: the listing gives index, name, duration and key count of each.
    for (const std::string& command : {std::string(), "convert --to bvh -o " + cli_run::quoted(bvh) + " "}) {
        INFO(command);
        const cli_run::Run none = cli_run::cli(command + cli_run::quoted(path));
        CHECK(none.status == 2);
        CHECK_THAT(none.err, Catch::Contains("--animation") && Catch::Contains("0 'walk' (1.00 s, 2 keys)") &&
                                 Catch::Contains("1 'run' (1.00 s, 2 keys)") && Catch::Contains("run with --help"));
        CHECK(std::count(none.err.begin(), none.err.end(), '\n') == 1);
        for (const char* wrong : {"jump", "2", "-1"}) {
            const cli_run::Run bad = cli_run::cli(command + "--animation=" + wrong + " " + cli_run::quoted(path));
            CHECK(bad.status == 2);
            CHECK_THAT(bad.err, Catch::Contains(std::string("no animation '") + wrong + "'") && Catch::Contains("1 'run'"));
        }
    }
    CHECK_FALSE(fs::exists(bvh));
    // Chosen well, the same file converts.
    CHECK(cli_run::cli("convert --to bvh -o " + cli_run::quoted(bvh) + " --animation run " + cli_run::quoted(path)).status == 0);
    CHECK(mocapseg::read_bvh(bvh).values.rows() == 2);
    // In a batch the other files are still segmented; the run's exit says the mistake was usage.
    const std::string amc = cli_run::quoted(test_support::sample_data("sample.amc"));
    const cli_run::Run batch = cli_run::cli(amc + " " + cli_run::quoted(path));
    CHECK(batch.status == 2);
    CHECK_THAT(batch.out, Catch::Contains("sample.amc") && Catch::Contains("--animation"));
    // --animation on a file with one motion is a mistake, not ignored.
    const cli_run::Run on_amc = cli_run::cli("--animation walk " + amc);
    CHECK(on_amc.status == 2);
    CHECK_THAT(on_amc.err, Catch::Contains("--animation chooses a scene's animation"));
    // A scene that cannot be read is the file's fault: exit 1.
    const fs::path broken = cli_run::scratch("cli-broken") / "broken.gltf";
    std::ofstream(broken, std::ios::binary) << g.text().substr(0, 100);
    CHECK(cli_run::cli(cli_run::quoted(broken.string())).status == 1);
}
