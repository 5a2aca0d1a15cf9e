// SPDX-License-Identifier: MIT
#include "mocapseg/features/motion_source.hpp"

#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/motion_format.hpp"
#include "mocapseg/io/scene.hpp"
#include "detail/text_scan.hpp"
#include "base/memory_stream.hpp"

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
    if (format != MotionFormat::scene && !input.animation.empty())
        throw OptionError(input_name, "option 'animation' chooses a scene's animation (FBX, glTF, Collada), and this file has one motion");
}

// Frames are read, then turned into features, a batch at a time: timing each step per batch
// rather than per frame keeps the clock's own cost out of the way.
constexpr std::size_t kBatchFrames = 64;

struct MotionSource::Impl {
    std::string path;
    std::optional<base::MemoryStream> memory;   // bytes given in memory, as a stream
    std::optional<std::uintmax_t> bytes;      // the input's size, if known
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

    void open(std::istream* in, MotionFormat format, const InputOptions& options);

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

// Opens the readers on `in`, or on the file at `path` when `in` is null.
void MotionSource::Impl::open(std::istream* in, MotionFormat format, const InputOptions& options) {
    validate(options);
    check_applies(options, format, path);
    const auto start = std::chrono::steady_clock::now();
    if (format == MotionFormat::amc) {
        if (options.skeleton && !options.asf.empty())
            throw OptionError("give an AMC's skeleton as option 'asf' or as a skeleton already read, not both");
        if (options.skeleton) skeleton = *options.skeleton;
        else if (!options.asf.empty()) skeleton = read_asf(options.asf);
        else if (in) throw Error(path, "an AMC that is not a file needs its skeleton: give one with option 'asf'");
        else skeleton = read_asf(find_skeleton(path));
        if (in) amc.emplace(*in, path, *skeleton);
        else amc.emplace(path, *skeleton);
        amc_frame_pending = amc->next(amc_frames[0]);
        if (!amc_frame_pending) throw Error(path, "no frames");
        features = FeatureExtractor::for_amc(*skeleton, amc->bones_present(), amc->degrees(), options.joints, path);
        std::vector<int> feature_bones;   // the other bones' values are only checked, not converted
        for (const std::string& joint : options.joints) feature_bones.push_back(skeleton->find(joint));
        amc->convert_only(feature_bones);
        fps = amc_default_fps;
    } else {
        if (format == MotionFormat::scene) {
            // Assimp reads files: a scene in memory or on a stream is refused rather than copied.
            if (in) throw Error(path, "an FBX, glTF or Collada scene is read from a file, not from memory or a stream");
            scene = read_scene_motion(path, {options.animation, options.fps});
            fps = bvh_frame_rate(scene->frame_time);
        } else {
            if (in) bvh.emplace(*in, path);
            else bvh.emplace(path);
            fps = bvh_frame_rate(bvh->frame_time());
        }
        // A scene's joints go through the same joint maps and features as a BVH file's.
        const BvhJointMap map = options.joint_map.empty() ? builtin_bvh_joint_map(hierarchy(), path)
                                                          : read_bvh_joint_map(options.joint_map);
        features = FeatureExtractor::for_bvh(hierarchy(), map, options.joints, path);
    }
    if (options.fps > 0.0) fps = options.fps;
    read_seconds = seconds_since(start);
}

MotionSource::MotionSource(const std::string& path, const InputOptions& options) : impl_(std::make_unique<Impl>()) {
    impl_->path = path;
    const MotionFormat format = require_motion_format(path);
    std::error_code no_size;   // e.g. a pipe
    const std::uintmax_t size = fs::file_size(path, no_size);
    if (!no_size) impl_->bytes = size;
    impl_->open(nullptr, format, options);
}

MotionSource::MotionSource(std::istream& in, const std::string& name, MotionFormat format, const InputOptions& options)
    : impl_(std::make_unique<Impl>()) {
    impl_->path = name;
    impl_->bytes = base::stream_bytes(in);
    impl_->open(&in, format, options);
}

MotionSource::MotionSource(std::string_view bytes, const std::string& name, MotionFormat format, const InputOptions& options)
    : impl_(std::make_unique<Impl>()) {
    impl_->path = name;
    impl_->bytes = bytes.size();
    impl_->open(&impl_->memory.emplace(bytes), format, options);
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
    const auto channels = static_cast<std::uintmax_t>(std::max(1, m.bvh->hierarchy().channel_count));
    const long by_size = m.bytes ? static_cast<long>(*m.bytes / (2 * channels) + 1) : m.bvh->frame_count();
    return std::min(m.bvh->frame_count(), by_size);
}

std::optional<std::uintmax_t> MotionSource::input_bytes() const { return impl_->bytes; }
std::uintmax_t MotionSource::bytes_read() const {
    const Impl& m = *impl_;
    if (m.scene) return m.bytes.value_or(0);   // loaded whole before the first frame
    return m.amc ? m.amc->bytes_read() : m.bvh->bytes_read();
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
