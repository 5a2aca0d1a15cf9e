// SPDX-License-Identifier: MIT
// The scene reader over Assimp (see mocapseg/io/scene.hpp for what is read and why).
#include "mocapseg/io/scene.hpp"

#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "detail/euler.hpp"
#include "detail/text_scan.hpp"

#include <assimp/Importer.hpp>
#include <assimp/ProgressHandler.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

// Debian's Assimp is built with its internal checks on (ASSIMP_BUILD_DEBUG), and a check that fails
// aborts the process: one hostile Collada file (fuzz-scene found an animation whose keys outrun its
// values, ColladaLoader.cpp:1743) would end a whole batch. Assimp calls this function through its
// dynamic symbol table, so this definition takes the place of its own: the failed check becomes an
// exception, which Assimp's importer (or the import thread below) turns into a failed import, one
// error naming the file. With a build of Assimp without the checks it is never called.
namespace Assimp {
__attribute__((visibility("default"))) void aiAssertViolation(const char* expression, const char* file, int line);
void aiAssertViolation(const char* expression, const char* file, int line) {
    throw std::runtime_error(std::string("an internal check of Assimp failed: ") + (expression ? expression : "?") + " (" +
                             (file ? file : "?") + ":" + std::to_string(line) + ")");
}
}  // namespace Assimp

namespace mocapseg {
namespace {

namespace fs = std::filesystem;

// Asks an abandoned import to stop at Assimp's next progress report (Assimp reports between steps).
class StopRequest : public Assimp::ProgressHandler {
public:
    bool Update(float) override { return !stop_; }
    void stop() { stop_ = true; }

private:
    std::atomic<bool> stop_{false};
};

std::string megabytes(std::uintmax_t bytes) { return detail::fixed(static_cast<double>(bytes) / (1 << 20), 1) + " MiB"; }

// One import, shared by the caller and the thread that runs it (which the bytes read must outlive).
struct Import {
    Assimp::Importer importer;
    StopRequest* stop = new StopRequest;   // the importer's from here on, which deletes it
    std::string bytes;                     // a scene read from memory
    const aiScene* scene = nullptr;
    std::string error;

    Import() { importer.SetProgressHandler(stop); }
};

// Where a scene comes from: a file at `name`, or `bytes` in the format `hint` ("fbx", "glb" ...)
// with `name` naming them in errors.
struct SceneSource {
    std::string name;
    const std::string* bytes = nullptr;
    std::string hint;
};

void refuse_size(const std::string& name, std::uintmax_t bytes) {
    if (bytes == 0) throw Error(name, "empty file, expected an FBX, glTF or Collada scene");
    if (bytes > max_scene_file_bytes)
        throw Error(name, "the file is " + megabytes(bytes) + ", more than the " + megabytes(max_scene_file_bytes) +
                              " read through Assimp, which loads a whole scene at once (about 5 times its size in memory)");
}

// The imported scene. Assimp runs on a thread of its own, so that a file it takes too long over (a
// hostile one may make it loop) fails alone: the caller stops waiting at the deadline and the import,
// asked to stop, runs on detached until it ends or the program does.
class LoadedScene {
public:
    LoadedScene(const SceneSource& source, double seconds) {
        const std::string& path = source.name;
        if (!(seconds > 0.0) || !std::isfinite(seconds))
            throw OptionError(path, "the import time limit must be a number of seconds > 0, found " + detail::shortest(seconds));
        if (source.bytes) {
            refuse_size(path, source.bytes->size());
        } else {
            std::error_code error;
            const fs::file_status status = fs::status(path, error);
            if (error || !fs::exists(status)) throw Error(path, "cannot open: no such file");
            if (!fs::is_regular_file(status)) throw Error(path, "cannot read: not a regular file");
            const std::uintmax_t bytes = fs::file_size(path, error);
            if (error) throw Error(path, "cannot read its size: " + error.message());
            refuse_size(path, bytes);
        }
        import_ = std::make_shared<Import>();
        if (source.bytes) import_->bytes = *source.bytes;
        // Pivot helper nodes ($AssimpFbx$_PreRotation ...) folded into each joint: one node per joint.
        import_->importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
        std::promise<void> done;
        std::future<void> finished = done.get_future();
        std::thread([import = import_, path, hint = source.hint, from_memory = source.bytes != nullptr,
                     done = std::move(done)]() mutable {
            try {
                constexpr unsigned steps = aiProcess_ValidateDataStructure;
                import->scene = from_memory ? import->importer.ReadFileFromMemory(import->bytes.data(), import->bytes.size(), steps, hint.c_str())
                                            : import->importer.ReadFile(path, steps);
                if (!import->scene) import->error = import->importer.GetErrorString();
            } catch (const std::bad_alloc&) {
                import->error = "out of memory importing the scene";
            } catch (const std::exception& e) {
                import->error = e.what();
            }
            done.set_value();
        }).detach();
        if (finished.wait_for(std::chrono::duration<double>(seconds)) != std::future_status::ready) {
            import_->stop->stop();
            throw Error(path, "Assimp took longer than " + detail::shortest(seconds) + " s to import the file, which was abandoned");
        }
        if (!import_->scene) {
            const std::string why = import_->error.empty() ? "no reason given" : import_->error;
            throw Error(path, "Assimp cannot read this file (corrupt, truncated or not a scene): " + text::shown(why));
        }
    }

    const aiScene& scene() const { return *import_->scene; }

private:
    std::shared_ptr<Import> import_;
};

std::string name_of(const aiString& name) { return std::string(name.C_Str(), name.length); }

double ticks_per_second(const aiAnimation& animation) { return animation.mTicksPerSecond > 0.0 ? animation.mTicksPerSecond : 0.0; }

// First and last key time (ticks) over all channels' rotation and position keys.
std::pair<double, double> key_span(const aiAnimation& animation) {
    double first = HUGE_VAL, last = -HUGE_VAL;
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
        const aiNodeAnim& channel = *animation.mChannels[c];
        if (channel.mNumRotationKeys > 0) {
            first = std::min(first, channel.mRotationKeys[0].mTime);
            last = std::max(last, channel.mRotationKeys[channel.mNumRotationKeys - 1].mTime);
        }
        if (channel.mNumPositionKeys > 0) {
            first = std::min(first, channel.mPositionKeys[0].mTime);
            last = std::max(last, channel.mPositionKeys[channel.mNumPositionKeys - 1].mTime);
        }
    }
    if (first > last) return {0.0, 0.0};
    return {first, last};
}

long most_rotation_keys(const aiAnimation& animation) {
    long most = 0;
    for (unsigned c = 0; c < animation.mNumChannels; ++c) most = std::max<long>(most, animation.mChannels[c]->mNumRotationKeys);
    return most;
}

// The keys' rate when every rotation key interval is a whole number of the shortest (within 1% of
// it: glTF stores times as 32-bit floats), in keys per second; nullopt with a description otherwise.
struct KeyRate {
    double rate = 0.0;
    std::string irregular;   // why there is none
};

KeyRate key_rate(const aiAnimation& animation) {
    const double tps = ticks_per_second(animation);
    if (tps <= 0.0) return {0.0, "the animation does not say how many ticks make a second"};
    double shortest = HUGE_VAL;
    const aiNodeAnim* densest = nullptr;
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
        const aiNodeAnim& channel = *animation.mChannels[c];
        for (unsigned k = 1; k < channel.mNumRotationKeys; ++k) {
            const double step = channel.mRotationKeys[k].mTime - channel.mRotationKeys[k - 1].mTime;
            if (step > 0.0 && step < shortest) shortest = step;
        }
        if (!densest || channel.mNumRotationKeys > densest->mNumRotationKeys) densest = &channel;
    }
    if (!densest || densest->mNumRotationKeys < 2 || !(shortest < HUGE_VAL))
        return {0.0, "no channel has two rotation keys to take a frame rate from"};
    // Times stored as 32-bit floats (glTF) are off by up to a few units of their last place, which
    // at an hour is 3% of a 120 fps frame: that much is rounding, not unevenness.
    const double slack = 4.0 * std::ldexp(std::max(std::abs(key_span(animation).first), std::abs(key_span(animation).second)), -23);
    // The interval: averaged over the densest channel when it is keyed every interval (which cancels
    // the rounding), else the shortest.
    const aiQuatKey* keys = densest->mRotationKeys;
    const unsigned n = densest->mNumRotationKeys;
    const double span = keys[n - 1].mTime - keys[0].mTime;
    double interval = shortest;
    if (std::abs(span / (n - 1) - shortest) <= 0.01 * shortest + slack) interval = span / (n - 1);
    for (unsigned c = 0; c < animation.mNumChannels; ++c) {
        const aiNodeAnim& channel = *animation.mChannels[c];
        for (unsigned k = 1; k < channel.mNumRotationKeys; ++k) {
            const double step = channel.mRotationKeys[k].mTime - channel.mRotationKeys[k - 1].mTime;
            if (std::abs(step - std::round(step / interval) * interval) > 0.01 * interval + slack)
                return {0.0, "the rotation keys are not uniform: node " + text::in_quotes(name_of(channel.mNodeName)) +
                                 " has keys " + detail::shortest(step / tps) + " s apart (keys " + std::to_string(k - 1) + " and " +
                                 std::to_string(k) + "), not a whole number of the key interval, " +
                                 detail::shortest(interval / tps) + " s"};
        }
    }
    double rate = tps / interval;
    // 120 fps stored as float milliseconds reads 119.99998: a rate within 1e-4 of a whole number is it.
    if (std::abs(rate - std::round(rate)) < 1e-4 * rate) rate = std::round(rate);
    return {rate, {}};
}

std::vector<SceneAnimation> list_animations(const aiScene& scene) {
    std::vector<SceneAnimation> list;
    for (unsigned a = 0; a < scene.mNumAnimations; ++a) {
        const aiAnimation& animation = *scene.mAnimations[a];
        SceneAnimation entry;
        entry.index = static_cast<int>(a);
        entry.name = name_of(animation.mName);
        const auto [first, last] = key_span(animation);
        const double tps = ticks_per_second(animation);
        entry.duration = tps > 0.0 ? (last - first) / tps : 0.0;
        entry.channels = static_cast<int>(animation.mNumChannels);
        entry.keys = most_rotation_keys(animation);
        entry.key_rate = key_rate(animation).rate;
        list.push_back(entry);
    }
    return list;
}

std::string listing(const std::vector<SceneAnimation>& animations) {
    std::string text;
    for (const SceneAnimation& a : animations)
        text += (text.empty() ? "" : "; ") + std::to_string(a.index) + " " + text::in_quotes(a.name) + " (" +
                detail::fixed(a.duration, 2) + " s, " + std::to_string(a.keys) + " keys)";
    return text;
}

const aiAnimation& choose_animation(const aiScene& scene, const std::string& path, const std::string& wanted) {
    if (scene.mNumAnimations == 0)
        throw Error(path, "no animation: the scene has no node animation to read (mocapseg reads skeletal animation; "
                          "mesh and morph animations are not read)");
    const std::vector<SceneAnimation> animations = list_animations(scene);
    if (wanted.empty()) {
        if (animations.size() == 1) return *scene.mAnimations[0];
        throw OptionError(path, std::to_string(animations.size()) + " animations: choose one with option 'animation' (NAME or INDEX): " +
                                    listing(animations));
    }
    for (const SceneAnimation& a : animations)
        if (a.name == wanted) return *scene.mAnimations[a.index];
    const std::optional<long> index = text::to_long(wanted);
    if (index && *index >= 0 && *index < static_cast<long>(animations.size())) return *scene.mAnimations[*index];
    throw OptionError(path, "no animation " + text::in_quotes(wanted) + " (option 'animation' takes a NAME or INDEX): " +
                                listing(animations));
}

Eigen::Quaterniond to_eigen(const aiQuaternion& q) { return Eigen::Quaterniond(q.w, q.x, q.y, q.z); }

// The rotation part of a transform (its scale and translation dropped); the identity for a
// degenerate one (a zero scale, a hostile file's NaN).
Eigen::Quaterniond rotation_of(const aiMatrix4x4& transform) {
    aiVector3D scaling, position;
    aiQuaternion rotation;
    transform.Decompose(scaling, rotation, position);
    Eigen::Quaterniond q = to_eigen(rotation);
    if (!std::isfinite(q.squaredNorm()) || q.squaredNorm() < 1e-12) return Eigen::Quaterniond::Identity();
    return q.normalized();
}

Eigen::Vector3d rest_offset(const aiNode& node) {
    return {node.mTransformation.a4, node.mTransformation.b4, node.mTransformation.c4};
}

// One joint of the sampled skeleton.
struct Joint {
    const aiNode* node = nullptr;
    int parent = -1;
    const aiNodeAnim* channel = nullptr;     // null: held at its rest pose
    Eigen::Quaterniond stored;               // the node's own rotation (what Assimp holds outside the keys)
    Eigen::Quaterniond rest_inverse;         // of its rest rotation relative to its parent
    Eigen::Quaterniond frame;                // G: rest orientation relative to the node above the skeleton
    std::vector<Eigen::Quaterniond> keys;    // the channel's rotation keys, checked and normalised
    std::vector<double> times;               // their times in ticks
    std::size_t cursor = 0;                  // key before the last sampled time
};

bool has_varying_position(const aiNodeAnim& channel) {
    for (unsigned k = 1; k < channel.mNumPositionKeys; ++k)
        if (!(channel.mPositionKeys[k].mValue == channel.mPositionKeys[0].mValue)) return true;
    return false;
}

bool has_varying_rotation(const aiNodeAnim& channel) {
    for (unsigned k = 1; k < channel.mNumRotationKeys; ++k) {
        const Eigen::Quaterniond a = to_eigen(channel.mRotationKeys[0].mValue), b = to_eigen(channel.mRotationKeys[k].mValue);
        if (std::abs(std::abs(a.normalized().dot(b.normalized())) - 1.0) > 1e-12) return true;
    }
    return false;
}

// The nodes of the skeleton in depth-first order, parents before children.
class SkeletonBuilder {
public:
    SkeletonBuilder(const aiScene& scene, const aiAnimation& animation, const std::string& path) : path_(path) {
        for (unsigned c = 0; c < animation.mNumChannels; ++c) {
            const aiNodeAnim* channel = animation.mChannels[c];
            const aiNode* node = scene.mRootNode ? scene.mRootNode->FindNode(channel->mNodeName) : nullptr;
            if (!node) continue;   // a channel of a node the scene lacks moves nothing
            channels_[node] = channel;
        }
        if (channels_.empty())
            throw Error(path, "no skeleton: animation " + text::in_quotes(name_of(animation.mName)) + " moves no node of the scene");
        top_ = skeleton_top();
        find_rest_poses(scene);
    }

    std::vector<Joint> joints() {
        std::vector<Joint> joints;
        add(*top_, -1, Eigen::Quaterniond::Identity(), joints);
        int animated = 0;
        for (const Joint& joint : joints) animated += joint.channel != nullptr;
        if (joints.size() < 2 || animated < 2)
            throw Error(path_, "no skeleton: the animation moves only node " + text::in_quotes(name_of(top_->mName)) +
                                   ", expected a hierarchy of animated joints");
        return joints;
    }

private:
    static int depth(const aiNode* node) {
        int d = 0;
        for (; node->mParent; node = node->mParent) ++d;
        return d;
    }

    static const aiNode* common_ancestor(const aiNode* a, const aiNode* b) {
        int da = depth(a), db = depth(b);
        for (; da > db; --da) a = a->mParent;
        for (; db > da; --db) b = b->mParent;
        while (a != b) a = a->mParent, b = b->mParent;
        return a;
    }

    // The node below which the skeleton hangs: the common ancestor of the nodes whose rotation the
    // animation changes (an armature object keyed at a constant pose is not part of it), less one
    // level when that ancestor is itself such a joint; its own transform, where exporters put the
    // axis convention and unit scale, is never read.
    const aiNode* skeleton_top() const {
        const aiNode* ancestor = nullptr;
        for (const auto& [node, channel] : channels_)
            if (has_varying_rotation(*channel)) ancestor = ancestor ? common_ancestor(ancestor, node) : node;
        if (!ancestor)
            for (const auto& [node, channel] : channels_) ancestor = ancestor ? common_ancestor(ancestor, node) : node;
        const auto found = channels_.find(ancestor);
        if (found != channels_.end() && has_varying_rotation(*found->second) && ancestor->mParent) return ancestor->mParent;
        return ancestor;
    }

    // Every node's rest transform in scene space: a skinned bone's bind pose (its mesh's node
    // transform times the inverse of the bone's offset matrix, which takes mesh space to bone space at
    // bind time; the first mesh it skins decides), else its parent's rest transform times the node's
    // own transform -- which is all a file without a skin says of its rest pose.
    void find_rest_poses(const aiScene& scene) {
        if (!scene.mRootNode) return;
        std::map<const aiNode*, aiMatrix4x4>& binds = binds_;
        std::vector<std::pair<const aiNode*, aiMatrix4x4>> stack{{scene.mRootNode, scene.mRootNode->mTransformation}};
        while (!stack.empty()) {   // the nodes' transforms as stored, and the binds from them
            const auto [node, global] = stack.back();
            stack.pop_back();
            for (unsigned i = 0; i < node->mNumMeshes; ++i) {
                if (node->mMeshes[i] >= scene.mNumMeshes) continue;
                const aiMesh& mesh = *scene.mMeshes[node->mMeshes[i]];
                for (unsigned b = 0; b < mesh.mNumBones; ++b) {
                    const aiBone& bone = *mesh.mBones[b];
                    const aiNode* joint = scene.mRootNode->FindNode(bone.mName);
                    aiMatrix4x4 offset = bone.mOffsetMatrix;
                    const float determinant = offset.Determinant();
                    if (!joint || binds.count(joint) || !std::isfinite(determinant) || determinant == 0.0f) continue;
                    binds[joint] = global * offset.Inverse();
                }
            }
            for (unsigned i = 0; i < node->mNumChildren; ++i) stack.emplace_back(node->mChildren[i], global * node->mChildren[i]->mTransformation);
        }
        std::vector<std::pair<const aiNode*, aiMatrix4x4>> rest{{scene.mRootNode, aiMatrix4x4()}};
        while (!rest.empty()) {
            auto [node, parent] = rest.back();
            rest.pop_back();
            const auto bound = binds.find(node);
            const aiMatrix4x4 global = bound != binds.end() ? bound->second : parent * node->mTransformation;
            rest_[node] = global;
            for (unsigned i = 0; i < node->mNumChildren; ++i) rest.emplace_back(node->mChildren[i], global);
        }
    }

    const aiMatrix4x4& rest_global(const aiNode& node) const { return rest_.at(&node); }

    // The rotation from `from`'s rest transform to `to`'s.
    Eigen::Quaterniond rest_between(const aiMatrix4x4& from, const aiMatrix4x4& to) const {
        aiMatrix4x4 inverse = from;
        return rotation_of(inverse.Inverse() * to);
    }

    bool leads_to_channel(const aiNode& node) const {
        if (channels_.count(&node)) return true;
        for (unsigned i = 0; i < node.mNumChildren; ++i)
            if (leads_to_channel(*node.mChildren[i])) return true;
        return false;
    }

    void add(const aiNode& node, int parent, const Eigen::Quaterniond& parent_frame, std::vector<Joint>& joints) const {
        Joint joint;
        joint.node = &node;
        joint.parent = parent;
        joint.stored = rotation_of(node.mTransformation);
        // A skinned joint's rest rotation is its bind pose's relative to its parent's rest; any
        // other joint's is its own transform's, read as it is (no float matrix products).
        const auto bound = binds_.find(&node);
        const Eigen::Quaterniond rest =
            bound != binds_.end() && node.mParent ? rest_between(rest_global(*node.mParent), bound->second) : joint.stored;
        joint.rest_inverse = rest.conjugate();
        joint.frame = parent < 0 ? Eigen::Quaterniond::Identity() : (parent_frame * rest).normalized();
        const auto found = channels_.find(&node);
        if (found != channels_.end()) joint.channel = found->second;
        const int index = static_cast<int>(joints.size());
        // The top node's own rotation is the scene's convention, not a joint's: children start from identity.
        const Eigen::Quaterniond children_frame = parent < 0 ? Eigen::Quaterniond::Identity() : joint.frame;
        joints.push_back(std::move(joint));
        for (unsigned i = 0; i < node.mNumChildren; ++i)
            if (leads_to_channel(*node.mChildren[i])) add(*node.mChildren[i], index, children_frame, joints);
    }

    std::string path_;
    std::map<const aiNode*, const aiNodeAnim*> channels_;
    std::map<const aiNode*, aiMatrix4x4> binds_;  // skinned joints' bind poses, in scene space
    std::map<const aiNode*, aiMatrix4x4> rest_;   // every node's rest transform, in scene space
    const aiNode* top_ = nullptr;
};

// Refuses an animation that moves joints but rotates none (marker or point-cloud rigs): importers
// give every channel its rest rotation as a key, so constant rotations are what "no rotation" reads as.
void require_rotation(const std::vector<Joint>& joints, const aiAnimation& animation, const std::string& path) {
    std::vector<std::string> moved;
    for (const Joint& joint : joints) {
        if (!joint.channel) continue;
        if (has_varying_rotation(*joint.channel)) return;
        if (has_varying_position(*joint.channel)) moved.push_back(text::in_quotes(name_of(joint.node->mName)));
    }
    if (moved.empty()) return;   // a held pose: constant features, which the pipeline reports as such
    std::string names;
    for (std::size_t i = 0; i < moved.size() && i < 3; ++i) names += (i ? ", " : "") + moved[i];
    throw Error(path, "animation " + text::in_quotes(name_of(animation.mName)) + " moves its joints only by translation (" +
                          std::to_string(moved.size()) + " joints, e.g. " + names + ", and no rotation): mocapseg reads joint "
                          "rotations; bake the motion onto a rotating skeleton before exporting");
}

// Checks a joint's rotation keys (finite, non-zero, times increasing) and keeps them normalised.
void load_keys(Joint& joint, const std::string& path) {
    const aiNodeAnim& channel = *joint.channel;
    const std::string node = text::in_quotes(name_of(channel.mNodeName));
    joint.keys.reserve(channel.mNumRotationKeys);
    joint.times.reserve(channel.mNumRotationKeys);
    for (unsigned k = 0; k < channel.mNumRotationKeys; ++k) {
        const aiQuatKey& key = channel.mRotationKeys[k];
        const Eigen::Quaterniond q = to_eigen(key.mValue);
        const double norm = q.squaredNorm();
        if (!std::isfinite(key.mTime) || !std::isfinite(norm) || norm < 1e-12)
            throw Error(path, "joint " + node + ": rotation key " + std::to_string(k) +
                                  " is not a rotation (expected a finite time and a non-zero quaternion)");
        if (k > 0 && !(key.mTime > joint.times.back()))
            throw Error(path, "joint " + node + ": rotation key " + std::to_string(k) + " at tick " + detail::shortest(key.mTime) +
                                  " does not follow key " + std::to_string(k - 1) + " at tick " + detail::shortest(joint.times.back()) +
                                  " (expected increasing times)");
        joint.keys.push_back(q.normalized());
        joint.times.push_back(key.mTime);
    }
}

// The joint's local rotation at `tick`: the keys' slerp, and more than `slack` ticks outside them
// what the channel's pre/post state says (the node's own rotation by default, else the nearest key, or a
// repeat); within the slack, float times (glTF) are rounding and the nearest key holds.
Eigen::Quaterniond local_rotation(Joint& joint, double tick, double slack) {
    const std::vector<double>& times = joint.times;
    const aiNodeAnim& channel = *joint.channel;
    if (times.size() > 1 && (tick < times.front() - slack || tick > times.back() + slack)) {
        const aiAnimBehaviour state = tick < times.front() ? channel.mPreState : channel.mPostState;
        if (state == aiAnimBehaviour_DEFAULT) return joint.stored;
        if (state == aiAnimBehaviour_REPEAT) {
            const double span = times.back() - times.front();
            tick = times.front() + std::fmod(std::fmod(tick - times.front(), span) + span, span);
            joint.cursor = 0;
        }
    }
    if (tick <= times.front()) return joint.keys.front();
    if (tick >= times.back()) return joint.keys.back();
    if (times[joint.cursor] > tick) joint.cursor = 0;
    while (joint.cursor + 2 < times.size() && times[joint.cursor + 1] <= tick) ++joint.cursor;
    const std::size_t k = joint.cursor;
    const double factor = (tick - times[k]) / (times[k + 1] - times[k]);
    return joint.keys[k].slerp(factor, joint.keys[k + 1]);
}

// A joint's channels "Zrotation Xrotation Yrotation": R = Rz Rx Ry, y applied first.
constexpr detail::EulerOrder joint_rotation_order{1, 0, 2};

BvhMotion sample(const aiScene& scene, const std::string& path, const SceneOptions& options) {
    const aiAnimation& animation = choose_animation(scene, path, options.animation);
    std::vector<Joint> joints = SkeletonBuilder(scene, animation, path).joints();
    require_rotation(joints, animation, path);
    bool any_rotation = false;
    for (Joint& joint : joints)
        if (joint.channel) {
            load_keys(joint, path);
            any_rotation = any_rotation || !joint.keys.empty();
        }
    if (!any_rotation)
        throw Error(path, "animation " + text::in_quotes(name_of(animation.mName)) + " has no rotation keys: mocapseg reads joint rotations");

    const double tps = ticks_per_second(animation);
    double fps = options.fps;
    if (fps <= 0.0) {
        const KeyRate rate = key_rate(animation);
        if (rate.rate <= 0.0) throw Error(path, rate.irregular + "; sample it at a frame rate with option 'fps'");
        // The bound of option 'fps': keys microseconds apart are no motion capture's frames.
        if (rate.rate > max_scene_key_rate)
            throw Error(path, "the rotation keys are " + detail::shortest(1.0 / rate.rate) + " s apart, more than " +
                                  detail::shortest(max_scene_key_rate) + " frames per second; sample it at a frame rate with option 'fps'");
        fps = rate.rate;
    } else if (tps <= 0.0) {
        throw Error(path, "the animation does not say how many ticks make a second, so its keys have no times");
    }
    const auto [first, last] = key_span(animation);
    const double frames_exact = (last - first) / tps * fps;
    if (options.max_frames < 1 || options.max_frames > max_scene_frames)
        throw OptionError(path, "the frame limit must be from 1 to " + std::to_string(max_scene_frames) + ", found " +
                                    std::to_string(options.max_frames));
    if (!(frames_exact < static_cast<double>(options.max_frames)))
        throw Error(path, "the animation is " + detail::shortest((last - first) / tps) + " s long, more than " +
                              std::to_string(options.max_frames) + " frames at " + detail::shortest(fps) + " fps");
    // glTF's float seconds put the last of 4579 keys at 4577.9995 frames: a hundredth of a frame is rounding.
    const long frames = static_cast<long>(std::floor(frames_exact + 0.01)) + 1;

    BvhMotion motion;
    motion.frame_time = 1.0 / fps;
    for (const Joint& joint : joints) {
        BvhJoint bvh;
        bvh.name = name_of(joint.node->mName);
        bvh.parent = joint.parent;
        bvh.offset = rest_offset(*joint.node);
        bvh.channels = {BvhChannel::Zrotation, BvhChannel::Xrotation, BvhChannel::Yrotation};
        bvh.first_channel = motion.hierarchy.channel_count;
        motion.hierarchy.channel_count += 3;
        motion.hierarchy.joints.push_back(std::move(bvh));
    }
    motion.values.resize(frames, motion.hierarchy.channel_count);
    std::vector<std::array<double, 3>> previous(joints.size(), std::array<double, 3>{0.0, 0.0, 0.0});
    const double slack = 0.01 * tps / fps;   // a hundredth of a frame, in ticks
    for (long f = 0; f < frames; ++f) {
        const double tick = std::min(first + static_cast<double>(f) / fps * tps, last);
        for (std::size_t j = 0; j < joints.size(); ++j) {
            Joint& joint = joints[j];
            Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
            if (!joint.keys.empty()) q = joint.frame * (joint.rest_inverse * local_rotation(joint, tick, slack)) * joint.frame.conjugate();
            previous[j] = detail::euler_angles(q, joint_rotation_order, previous[j]);
            for (int i = 0; i < 3; ++i)   // listed last-applied first
                motion.values(f, static_cast<Eigen::Index>(3 * j) + i) = previous[j][static_cast<std::size_t>(2 - i)] * (180.0 / M_PI);
        }
    }
    return motion;
}

}  // namespace

bool scene_reader_available() { return true; }

std::vector<SceneAnimation> read_scene(const std::string& path) {
    const LoadedScene loaded({path, nullptr, {}}, max_scene_import_seconds);
    return list_animations(loaded.scene());
}

namespace {

BvhMotion read_motion(const SceneSource& source, const SceneOptions& options) {
    const LoadedScene loaded(source, options.import_seconds);
    try {
        return sample(loaded.scene(), source.name, options);
    } catch (const std::bad_alloc&) {
        throw Error(source.name, "out of memory sampling the animation");
    }
}

}  // namespace

BvhMotion read_scene_motion(const std::string& path, const SceneOptions& options) { return read_motion({path, nullptr, {}}, options); }

BvhMotion read_scene_motion_bytes(const std::string& bytes, const std::string& format, const std::string& name,
                                  const SceneOptions& options) {
    static const char* const formats[] = {"fbx", "gltf", "glb", "dae"};
    if (std::find(std::begin(formats), std::end(formats), format) == std::end(formats))
        throw OptionError(name, "a scene in memory needs its format: expected \"fbx\", \"gltf\", \"glb\" or \"dae\", found " +
                                    text::in_quotes(format));
    return read_motion({name, &bytes, format}, options);
}

}  // namespace mocapseg
