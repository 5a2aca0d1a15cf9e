// SPDX-License-Identifier: MIT
#include "mocapseg/features/motion_source.hpp"

#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/motion_format.hpp"
#include "mocapseg/io/scene.hpp"
#include "detail/paths.hpp"
#include "detail/text_scan.hpp"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>

namespace mocapseg {
namespace fs = std::filesystem;

namespace {

constexpr double amc_default_fps = 120.0;  // the CMU database's capture rate; AMC files do not state it

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

std::string find_skeleton(const std::string& amc_path) {
    const fs::path amc(amc_path);
    const fs::path folder = amc.has_parent_path() ? amc.parent_path() : fs::path(".");
    // CMU names trials SS_TT.amc after the subject's SS.asf.
    const std::string stem = amc.stem().string();
    const fs::path subject = folder / (stem.substr(0, stem.find('_')) + ".asf");
    std::error_code ec;
    if (fs::is_regular_file(subject, ec)) return subject.string();

    std::vector<fs::path> candidates;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec))
        if (detail::lowercase_extension(it->path().string()) == ".asf" && it->is_regular_file(ec)) candidates.push_back(it->path());
    if (candidates.size() == 1) return candidates.front().string();
    throw Error(amc_path, candidates.empty() ? "no skeleton found: expected " + subject.string() +
                                                   " or one .asf file in that folder; name one with option 'asf'"
                                             : "several .asf files beside it and none named " + subject.filename().string() +
                                                   "; name one with option 'asf'");
}

void validate(const InputOptions& input) {
    if (!(input.fps == 0.0 || (input.fps >= min_fps_override && input.fps <= max_fps_override)))
        throw OptionError("invalid option 'fps' (frame rate): must be 0 (the file's) or from 1e-06 to 1e+06, got " +
                          detail::exact(input.fps));
    if (input.joints.empty()) throw OptionError("invalid option 'joints': expected at least one joint name");
    std::vector<std::string> sorted = input.joints;
    std::sort(sorted.begin(), sorted.end());
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice != sorted.end())
        throw OptionError("invalid option 'joints': expected each joint once, found " + text::in_quotes(*twice) + " twice");
}

void check_applies(const InputOptions& input, std::optional<MotionFormat> format, const std::string& input_name) {
    if (format == MotionFormat::bvh && !input.asf.empty())
        throw OptionError(input_name, "option 'asf' (an ASF skeleton) applies to AMC input only, and this is BVH");
    if (format == MotionFormat::amc && !input.joint_map.empty())
        throw OptionError(input_name, "option 'joint_map' (a BVH joint map) applies to BVH input only, and this is AMC");
}

// Frames are read, then turned into features, a batch at a time: timing each step per batch
// rather than per frame keeps the clock's own cost out of the way.
constexpr std::size_t kBatchFrames = 64;

struct MotionSource::Impl {
    std::string path;
    double fps = 0.0;
    std::optional<Skeleton> skeleton;   // AMC only; the reader refers to it
    std::optional<AmcReader> amc;
    std::vector<AmcFrame> amc_frames = std::vector<AmcFrame>(kBatchFrames);
    bool amc_frame_pending = false;     // amc_frames[0], read early to learn which bones it carries
    std::optional<BvhReader> bvh;
    std::vector<std::vector<double>> bvh_values = std::vector<std::vector<double>>(kBatchFrames);
    std::optional<BvhMotion> scene;     // a scene, sampled whole: Assimp loads it whole anyway
    Eigen::Index scene_row = 0;
    std::optional<FeatureExtractor> features;
    std::vector<double> batch;          // feature rows of the current batch, back to back
    std::size_t batch_rows = 0;
    std::size_t next_row = 0;
    double read_seconds = 0.0;
    double feature_seconds = 0.0;

    bool read_values(std::size_t slot) {
        if (amc) {
            const bool more = amc_frame_pending || amc->next(amc_frames[slot]);
            amc_frame_pending = false;
            return more;
        }
        if (scene) {
            if (scene_row == scene->values.rows()) return false;
            const Eigen::RowVectorXd row = scene->values.row(scene_row++);
            bvh_values[slot].assign(row.data(), row.data() + row.size());
            return true;
        }
        return bvh->next(bvh_values[slot]);
    }

    const double* values(std::size_t slot) const { return amc ? amc_frames[slot].values.data() : bvh_values[slot].data(); }
    const BvhHierarchy& hierarchy() const { return scene ? scene->hierarchy : bvh->hierarchy(); }

    // Reads up to a batch of frames and computes their features; false when none is left.
    bool read_batch() {
        const auto start = std::chrono::steady_clock::now();
        batch_rows = 0;
        while (batch_rows < kBatchFrames && read_values(batch_rows)) ++batch_rows;
        const auto read_end = std::chrono::steady_clock::now();
        read_seconds += std::chrono::duration<double>(read_end - start).count();
        const auto dimension = static_cast<std::size_t>(features->dimension());
        batch.resize(kBatchFrames * dimension);
        for (std::size_t row = 0; row < batch_rows; ++row) features->extract(values(row), batch.data() + row * dimension);
        feature_seconds += seconds_since(read_end);
        next_row = 0;
        return batch_rows > 0;
    }
};

MotionSource::MotionSource(const std::string& path, const InputOptions& options) : impl_(std::make_unique<Impl>()) {
    const std::optional<MotionFormat> format = motion_format(path);
    validate(options);
    check_applies(options, format, path);
    Impl& m = *impl_;
    m.path = path;
    const auto start = std::chrono::steady_clock::now();
    if (format != MotionFormat::scene && !options.animation.empty())
        throw OptionError(path, "option 'animation' chooses a scene's animation (FBX, glTF, Collada), and this file has one motion");
    if (format == MotionFormat::amc) {
        const std::string asf = options.asf.empty() ? find_skeleton(path) : options.asf;
        m.skeleton = read_asf(asf);
        m.amc.emplace(path, *m.skeleton);
        m.amc_frame_pending = m.amc->next(m.amc_frames[0]);
        if (!m.amc_frame_pending) throw Error(path, "no frames");
        m.features = FeatureExtractor::for_amc(*m.skeleton, m.amc->bones_present(), m.amc->degrees(), options.joints, path);
        std::vector<int> feature_bones;   // the other bones' values are only checked, not converted
        for (const std::string& joint : options.joints) feature_bones.push_back(m.skeleton->find(joint));
        m.amc->convert_only(feature_bones);
        m.fps = amc_default_fps;
    } else if (format == MotionFormat::bvh || format == MotionFormat::scene) {
        if (format == MotionFormat::bvh) {
            m.bvh.emplace(path);
            m.fps = bvh_frame_rate(m.bvh->frame_time());
        } else {
            m.scene = read_scene_motion(path, {options.animation, options.fps});
            m.fps = bvh_frame_rate(m.scene->frame_time);
        }
        // A scene's joints go through the same joint maps and features as a BVH file's.
        const BvhJointMap map = options.joint_map.empty() ? builtin_bvh_joint_map(m.hierarchy(), path)
                                                          : read_bvh_joint_map(options.joint_map);
        m.features = FeatureExtractor::for_bvh(m.hierarchy(), map, options.joints, path);
    } else {
        throw Error(path, "unknown motion file type '" + detail::lowercase_extension(path) +
                              "': expected .amc, .bvh, .fbx, .gltf, .glb or .dae");
    }
    if (options.fps > 0.0) m.fps = options.fps;
    m.read_seconds = seconds_since(start);
}

MotionSource::~MotionSource() = default;
MotionSource::MotionSource(MotionSource&&) noexcept = default;
MotionSource& MotionSource::operator=(MotionSource&&) noexcept = default;

double MotionSource::fps() const { return impl_->fps; }
int MotionSource::dimension() const { return impl_->features->dimension(); }
const std::string& MotionSource::path() const { return impl_->path; }
long MotionSource::max_frames() const {
    const Impl& m = *impl_;
    if (m.amc) return static_cast<long>(m.amc->max_frames());
    if (m.scene) return static_cast<long>(m.scene->values.rows());
    // Each value of a motion line takes at least a digit and a separator.
    std::error_code error;
    const std::uintmax_t file_bytes = fs::file_size(m.path, error);
    const auto channels = static_cast<std::uintmax_t>(std::max(1, m.bvh->hierarchy().channel_count));
    const long by_size = error ? m.bvh->frame_count() : static_cast<long>(file_bytes / (2 * channels) + 1);
    return std::min(m.bvh->frame_count(), by_size);
}

double MotionSource::read_seconds() const { return impl_->read_seconds; }
double MotionSource::feature_seconds() const { return impl_->feature_seconds; }

bool MotionSource::next(double* out) {
    Impl& m = *impl_;
    if (m.next_row == m.batch_rows && !m.read_batch()) return false;
    const auto dimension = static_cast<std::size_t>(m.features->dimension());
    const double* row = m.batch.data() + m.next_row++ * dimension;
    std::copy(row, row + dimension, out);
    return true;
}

}  // namespace mocapseg
