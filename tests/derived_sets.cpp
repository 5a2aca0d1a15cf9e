// SPDX-License-Identifier: MIT
#include "derived_sets.hpp"

#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/features/extractor.hpp>
#include <mocapseg/io/asf.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

namespace derived {
namespace {

constexpr double pi = 3.14159265358979323846;
const std::vector<std::string> development_recordings{"86_01", "86_09", "13_29", "14_14"};

long frames_of(double seconds, double fps) { return std::lround(seconds * fps); }

std::string number_text(double x) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", x);
    return text;
}

std::string seconds_text(double seconds) { return number_text(seconds) + " s"; }

/// Quaternions (w, x, y, z) of every bone with a rotational dof, the root's included, each made
/// continuous in sign along the take so that frame differences are rotation differences.
Eigen::MatrixXd rotation_track(const Take& take) {
    std::vector<std::string> rotating;
    for (const mocapseg::Bone& bone : take.skeleton->bones)
        if (std::any_of(bone.dofs.begin(), bone.dofs.end(), [](mocapseg::Dof d) { return mocapseg::rotation_axis(d) >= 0; }))
            rotating.push_back(bone.name);
    const auto extractor =
        mocapseg::FeatureExtractor::for_amc(*take.skeleton, take.motion.bones_present, take.motion.degrees, rotating, take.name);
    Eigen::MatrixXd track = extractor.extract_all(take.motion.values);
    for (Eigen::Index f = 1; f < track.rows(); ++f)
        for (Eigen::Index j = 0; j < track.cols(); j += 4)
            if (track.row(f).segment(j, 4).dot(track.row(f - 1).segment(j, 4)) < 0) track.row(f).segment(j, 4) *= -1;
    return track;
}

/// Squared pose distance of two rows of a rotation track, each joint's sign chosen to fit.
double pose_distance2(const Eigen::MatrixXd& track, Eigen::Index a, Eigen::Index b) {
    double sum = 0;
    for (Eigen::Index j = 0; j < track.cols(); j += 4) {
        const auto qa = track.row(a).segment(j, 4), qb = track.row(b).segment(j, 4);
        sum += std::min((qa - qb).squaredNorm(), (qa + qb).squaredNorm());
    }
    return sum;
}

/// The value below which `share` of `values` lie (nearest rank); 0 for none.
double quantile(std::vector<double> values, double share) {
    if (values.empty()) return 0;
    const auto rank = static_cast<std::ptrdiff_t>(share * static_cast<double>(values.size() - 1));
    std::nth_element(values.begin(), values.begin() + rank, values.end());
    return values[static_cast<std::size_t>(rank)];
}

double median(const std::vector<double>& values) { return quantile(values, 0.5); }

/// Value indices of the root's x and z translation (the floor plane of CMU data, y is up).
std::pair<int, int> root_floor_channels(const Take& take) {
    const mocapseg::Bone& root = take.skeleton->bones.front();
    int x = -1, z = -1;
    for (std::size_t d = 0; d < root.dofs.size(); ++d) {
        if (root.dofs[d] == mocapseg::Dof::tx) x = take.motion.offsets[0] + static_cast<int>(d);
        if (root.dofs[d] == mocapseg::Dof::tz) z = take.motion.offsets[0] + static_cast<int>(d);
    }
    if (x < 0 || z < 0) throw std::runtime_error(take.name + ": the root has no tx / tz channel to continue");
    return {x, z};
}

/// Index of the truth segment holding 1-based `frame`, or -1.
int segment_at(const mocapseg::TrialTruth& truth, long frame) {
    for (std::size_t s = 0; s < truth.segments.size(); ++s)
        if (truth.segments[s].start_frame <= frame && frame <= truth.segments[s].end_frame) return static_cast<int>(s);
    return -1;
}

/// The join after `boundary` rows of `take`, blended over `half` rows either side: the largest step
/// and second difference within the blend against the medians of the rest of its truth segment.
Splice measure_splice(const Take& take, const Eigen::MatrixXd& track, long boundary, long removed, long half) {
    Splice s;
    s.boundary = boundary;
    s.removed = removed;
    const auto step = [&](Eigen::Index t) { return std::sqrt(pose_distance2(track, t, t - 1)); };
    const auto second = [&](Eigen::Index t) { return (track.row(t + 1) - 2 * track.row(t) + track.row(t - 1)).norm(); };
    const auto [x, z] = root_floor_channels(take);
    const auto root_step = [&, x = x, z = z](Eigen::Index t) {
        return std::hypot(take.motion.values(t, x) - take.motion.values(t - 1, x), take.motion.values(t, z) - take.motion.values(t - 1, z));
    };
    const mocapseg::TruthSegment& seg = take.truth.segments.at(static_cast<std::size_t>(segment_at(take.truth, boundary + 1)));
    std::vector<double> steps, seconds, root_steps;
    for (Eigen::Index t = std::max<Eigen::Index>(seg.start_frame, 1); t + 1 < seg.end_frame && t + 1 < track.rows(); ++t) {
        if (t >= boundary - half - 1 && t <= boundary + half) {   // the blend, and a row either side
            s.step = std::max(s.step, step(t));
            s.velocity_change = std::max(s.velocity_change, second(t));
            s.root_step = std::max(s.root_step, root_step(t));
            continue;
        }
        steps.push_back(step(t));
        seconds.push_back(second(t));
        root_steps.push_back(root_step(t));
    }
    s.typical_step = median(steps);
    s.typical_velocity_change = median(seconds);
    s.typical_root_step = median(root_steps);
    s.high_step = quantile(steps, 0.95);
    s.high_velocity_change = quantile(seconds, 0.95);
    s.high_root_step = quantile(root_steps, 0.95);
    return s;
}

/// Euler angles about `axes` (applied in order) of `q`, the solution nearest `reference` (radians).
Eigen::Vector3d euler_near(const Eigen::Quaterniond& q, const std::vector<int>& axes, const Eigen::Vector3d& reference) {
    // R = R_k(c) R_j(b) R_i(a) for axes (i, j, k); Eigen gives (c, b, a), and (c + pi, pi - b, a + pi)
    // is the same rotation.
    const Eigen::Vector3d cba = q.toRotationMatrix().eulerAngles(axes[2], axes[1], axes[0]);
    const Eigen::Vector3d first(cba[2], cba[1], cba[0]), other(cba[2] + pi, pi - cba[1], cba[0] + pi);
    const auto unwrapped = [&](Eigen::Vector3d angles) {
        for (int i = 0; i < 3; ++i) angles[i] += 2 * pi * std::round((reference[i] - angles[i]) / (2 * pi));
        return angles;
    };
    const Eigen::Vector3d a = unwrapped(first), b = unwrapped(other);
    return (a - reference).squaredNorm() <= (b - reference).squaredNorm() ? a : b;
}

std::vector<int> rotation_axes(const mocapseg::Bone& bone, std::vector<int>* dof_index = nullptr) {
    std::vector<int> axes;
    for (std::size_t d = 0; d < bone.dofs.size(); ++d)
        if (mocapseg::rotation_axis(bone.dofs[d]) >= 0) {
            axes.push_back(mocapseg::rotation_axis(bone.dofs[d]));
            if (dof_index != nullptr) dof_index->push_back(static_cast<int>(d));
        }
    return axes;
}

/// Distance from `p` to the segment [a, b].
double distance_to_segment(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    const Eigen::Vector3d ab = b - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (p - (a + t * ab)).norm();
}

/// Frame `a` with `bones` moved toward frame `b` by `w` (0: a, 1: b): three-dof rotations by slerp,
/// one axis (where slerp is this) and two (a bone cannot take every slerped rotation, its angles
/// blended stay one it can make) and translations linearly. A bone equal in both is copied exactly.
Eigen::RowVectorXd blend(const Take& take, const Eigen::RowVectorXd& a, const Eigen::RowVectorXd& b, double w, const std::vector<int>& bones) {
    Eigen::RowVectorXd out = a;
    const double unit = take.motion.degrees ? pi / 180 : 1.0;
    for (const int bone : bones) {
        const int first = take.motion.offsets[static_cast<std::size_t>(bone)], end = take.motion.offsets[static_cast<std::size_t>(bone) + 1];
        if (a.segment(first, end - first) == b.segment(first, end - first)) continue;
        for (int v = first; v < end; ++v) out[v] = (1 - w) * a[v] + w * b[v];
        std::vector<int> dof;
        const std::vector<int> axes = rotation_axes(take.skeleton->bones[static_cast<std::size_t>(bone)], &dof);
        if (axes.size() != 3) continue;
        double x[3], y[3];
        Eigen::Vector3d reference;
        for (int i = 0; i < 3; ++i) {
            x[i] = a[first + dof[static_cast<std::size_t>(i)]], y[i] = b[first + dof[static_cast<std::size_t>(i)]];
            reference[i] = out[first + dof[static_cast<std::size_t>(i)]] * unit;
        }
        const Eigen::Quaterniond qa = mocapseg::quaternion_from_euler(axes, x, take.motion.degrees);
        const Eigen::Quaterniond qb = mocapseg::quaternion_from_euler(axes, y, take.motion.degrees);
        const Eigen::Vector3d angles = euler_near(qa.slerp(w, qb), axes, reference);
        for (int i = 0; i < 3; ++i) out[first + dof[static_cast<std::size_t>(i)]] = angles[i] / unit;
    }
    return out;
}

/// Half the window a splice blends over: 0.125 s either side of the join.
long blend_half(double fps) { return std::max(1L, frames_of(0.125, fps)); }

/// Smoothstep: weight and rate continuous at 0 and 1.
double smoothstep(double u) { return u * u * (3 - 2 * u); }

/// "rhumerus dof 2": the bone and dof of value index `v`.
std::string value_name(const mocapseg::Skeleton& skeleton, const std::vector<int>& offsets, std::size_t v) {
    std::size_t b = 0;
    while (b + 1 < offsets.size() && static_cast<std::size_t>(offsets[b + 1]) <= v) ++b;
    return skeleton.bones[b].name + " dof " + std::to_string(v - static_cast<std::size_t>(offsets[b]) + 1);
}

int bone(const mocapseg::Skeleton& skeleton, const std::string& name) {
    const int b = skeleton.find(name);
    if (b < 0) throw std::runtime_error("skeleton '" + skeleton.name + "' has no bone " + name);
    return b;
}

}  // namespace

std::string source_of(const std::string& recording) { return recording.rfind("86", 0) == 0 ? "subject 86" : "exercise"; }

std::string file_stem(const std::string& name) {
    std::string stem = name;
    for (char& c : stem)
        if (c == ' ') c = '_';
    return stem;
}

bool development_available(const std::string& cmu_dir, const std::string& exercise_dir) {
    namespace fs = std::filesystem;
    return fs::exists(cmu_dir + "/86.asf") && fs::exists(cmu_dir + "/86_01.amc") && fs::exists(cmu_dir + "/86_09.amc") &&
           fs::exists(cmu_dir + "/truth/barbic2004.tsv") && fs::exists(cmu_dir + "/truth/aca_labels.tsv") &&
           fs::exists(exercise_dir + "/13.asf") && fs::exists(exercise_dir + "/14.asf") && fs::exists(exercise_dir + "/13_29.amc") &&
           fs::exists(exercise_dir + "/14_14.amc") && fs::exists(exercise_dir + "/truth/fox2014_cuts.tsv") &&
           fs::exists(exercise_dir + "/truth/fox2014_labels.tsv");
}

std::vector<Take> load_development(const std::string& cmu_dir, const std::string& exercise_dir) {
    mocapseg::TruthSet truth;
    for (const std::string& file : {cmu_dir + "/truth/barbic2004.tsv", cmu_dir + "/truth/aca_labels.tsv",
                                    exercise_dir + "/truth/fox2014_cuts.tsv", exercise_dir + "/truth/fox2014_labels.tsv"})
        truth = mocapseg::merge_truth(std::move(truth), mocapseg::read_truth(file));
    std::map<std::string, std::shared_ptr<const mocapseg::Skeleton>> skeletons;
    std::vector<Take> takes;
    for (const std::string& recording : development_recordings) {
        const std::string folder = source_of(recording) == "subject 86" ? cmu_dir : exercise_dir;
        const std::string subject = recording.substr(0, recording.find('_'));
        Take take;
        take.name = take.recording = recording;
        take.asf = folder + "/" + subject + ".asf";
        auto& skeleton = skeletons[subject];
        if (!skeleton) skeleton = std::make_shared<const mocapseg::Skeleton>(mocapseg::read_asf(take.asf));
        take.skeleton = skeleton;
        take.motion = mocapseg::read_amc(folder + "/" + recording + ".amc", *skeleton);
        take.truth = truth.at(recording);
        take.truth.frames = take.motion.values.rows();
        for (long f = 1; f <= take.truth.frames; ++f) take.source_frames.push_back(f);
        takes.push_back(std::move(take));
    }
    return takes;
}

Eigen::MatrixXd features(const Take& take) {
    return mocapseg::FeatureExtractor::for_amc(*take.skeleton, take.motion.bones_present, take.motion.degrees, mocapseg::default_joints(),
                                               take.name)
        .extract_all(take.motion.values);
}

mocapseg::TrialTruth map_truth(const mocapseg::TrialTruth& truth, const std::vector<long>& source_frames) {
    const long frames = static_cast<long>(source_frames.size());
    // The segment ending at frame b keeps the take's frames that come from frames <= b.
    const auto boundary = [&](long b) {
        return static_cast<long>(std::upper_bound(source_frames.begin(), source_frames.end(), b) - source_frames.begin());
    };
    const auto inside = [&](long b) { return std::clamp(boundary(b), 1L, std::max(1L, frames - 1)); };
    mocapseg::TrialTruth mapped;
    mapped.has_cuts = truth.has_cuts;
    mapped.frames = frames;
    for (const mocapseg::TruthCut& cut : truth.cuts) {
        const long most_likely = boundary(cut.most_likely);
        if (most_likely <= 0 || most_likely >= frames) continue;   // the take starts or ends there: no cut
        mapped.cuts.push_back({inside(cut.earliest), most_likely, inside(cut.latest), cut.label_before});
    }
    for (const mocapseg::TruthSegment& segment : truth.segments) {
        const long start = boundary(segment.start_frame - 1) + 1, end = boundary(segment.end_frame);
        if (end >= start) mapped.segments.push_back({segment.label, start, end});
    }
    return mapped;
}

Take select_rows(const Take& take, const std::vector<long>& rows, const std::string& name) {
    Take result;
    result.name = name;
    result.recording = take.recording;
    result.skeleton = take.skeleton;
    result.asf = take.asf;
    result.fps = take.fps;
    result.motion.offsets = take.motion.offsets;
    result.motion.bones_present = take.motion.bones_present;
    result.motion.degrees = take.motion.degrees;
    result.motion.values.resize(static_cast<Eigen::Index>(rows.size()), take.motion.values.cols());
    std::vector<long> frames;   // 1-based take frames
    for (std::size_t r = 0; r < rows.size(); ++r) {
        result.motion.values.row(static_cast<Eigen::Index>(r)) = take.motion.values.row(static_cast<Eigen::Index>(rows[r]));
        result.motion.frame_numbers.push_back(static_cast<long>(r) + 1);
        result.source_frames.push_back(take.source_frames[static_cast<std::size_t>(rows[r])]);
        frames.push_back(rows[r] + 1);
    }
    result.truth = map_truth(take.truth, frames);
    return result;
}

Take trimmed(const Take& take, double keep_s) {
    if (take.truth.cuts.empty()) throw std::runtime_error(take.name + ": no truth cuts to trim around");
    long first = take.truth.cuts.front().most_likely, last = first;
    for (const mocapseg::TruthCut& cut : take.truth.cuts) first = std::min(first, cut.most_likely), last = std::max(last, cut.most_likely);
    const long keep = frames_of(keep_s, take.fps);
    if (first - keep < 0 || last + keep > take.truth.frames)
        throw std::runtime_error(take.name + ": too short to keep " + seconds_text(keep_s) + " around its first and last cut");
    std::vector<long> rows;
    for (long r = first - keep; r < last + keep; ++r) rows.push_back(r);
    return select_rows(take, rows, take.name + " trimmed " + seconds_text(keep_s));
}

SpliceChoice find_splice(const Take& take, const SpliceSearch& search) {
    const Eigen::MatrixXd track = rotation_track(take);
    const long rows = track.rows();
    SpliceChoice best;
    const long p_min = std::max(search.first + search.guard, static_cast<long>(search.window));
    const long q_max = std::min(search.last + 1 - search.guard, rows - 1 - search.window);
    for (long p = p_min; p + search.min_removed <= q_max; ++p)
        for (long q = p + std::max(search.min_removed, 0L); q <= std::min(p + search.max_removed, q_max); ++q) {
            double d = 0;
            for (int k = -search.window; k <= search.window && (best.p < 0 || d < best.distance); ++k) d += pose_distance2(track, p + k, q + k);
            if (best.p < 0 || d < best.distance) best = {p, q, d};
        }
    return best;
}

Take spliced(const Take& take, const std::vector<SpliceChoice>& cuts, const std::string& name) {
    std::vector<long> rows;
    long next = 0;
    for (const SpliceChoice& cut : cuts) {
        if (cut.p < next || cut.q < cut.p || cut.q > take.motion.values.rows())
            throw std::runtime_error(take.name + ": splices must be increasing, disjoint and inside the take");
        for (long r = next; r < cut.p; ++r) rows.push_back(r);
        next = cut.q;
    }
    for (long r = next; r < take.motion.values.rows(); ++r) rows.push_back(r);
    Take result = select_rows(take, rows, name);
    // The later part continues from where the earlier would have gone: frame q takes frame p's place.
    const auto [x, z] = root_floor_channels(take);
    const long rows_in = take.motion.values.rows(), half = blend_half(take.fps);
    std::vector<int> every_bone(take.skeleton->bones.size());
    for (std::size_t b = 0; b < every_bone.size(); ++b) every_bone[b] = static_cast<int>(b);
    long removed = 0;
    double dx = 0, dz = 0;   // the offset of the rows before the join
    std::vector<long> boundaries;
    for (const SpliceChoice& cut : cuts) {
        const long boundary = cut.p - removed;
        removed += cut.q - cut.p;
        boundaries.push_back(boundary);
        if (cut.p - half < 0 || cut.q + half > rows_in || cut.p + half > rows_in)
            throw std::runtime_error(take.name + ": a splice needs " + std::to_string(half) + " frames either side of its join");
        const auto shifted = [&, x = x, z = z](long row, double ox, double oz) {
            Eigen::RowVectorXd r = take.motion.values.row(row);
            r[x] += ox, r[z] += oz;
            return r;
        };
        const double before_x = dx, before_z = dz;
        if (cut.q < rows_in) dx += take.motion.values(cut.p, x) - take.motion.values(cut.q, x), dz += take.motion.values(cut.p, z) - take.motion.values(cut.q, z);
        for (long r = boundary; r < result.motion.values.rows(); ++r) result.motion.values(r, x) += dx - before_x, result.motion.values(r, z) += dz - before_z;
        // Kovar et al.'s transition: over the window around the join, frames of both sides slerped.
        for (long i = 0; i < 2 * half; ++i) {
            const double w = smoothstep((static_cast<double>(i) + 0.5) / static_cast<double>(2 * half));
            result.motion.values.row(boundary - half + i) =
                blend(take, shifted(cut.p - half + i, before_x, before_z), shifted(cut.q - half + i, dx, dz), w, every_bone);
        }
    }
    const Eigen::MatrixXd track = rotation_track(result);
    for (std::size_t c = 0; c < cuts.size(); ++c) {
        result.splices.push_back(measure_splice(result, track, boundaries[c], cuts[c].q - cuts[c].p, half));
        result.marks.push_back(boundaries[c]);
    }
    return result;
}

Take shortened(const Take& take, std::size_t segment, double remain_s, double tolerance_s) {
    if (segment == 0 || segment + 1 >= take.truth.segments.size())
        throw std::runtime_error(take.name + ": only a middle segment is shortened");
    const mocapseg::TruthSegment& seg = take.truth.segments[segment];
    const long length = seg.end_frame - seg.start_frame + 1, removed = length - frames_of(remain_s, take.fps);
    const long tolerance = frames_of(tolerance_s, take.fps);
    SpliceSearch search;
    search.first = seg.start_frame - 1;
    search.last = seg.end_frame - 1;
    search.guard = frames_of(0.25, take.fps) + blend_half(take.fps);
    search.min_removed = std::max(1L, removed - tolerance);
    search.max_removed = removed + tolerance;
    const SpliceChoice choice = find_splice(take, search);
    if (choice.p < 0)
        throw std::runtime_error(take.name + ": " + seg.label + " cannot be shortened to " + seconds_text(remain_s));
    return spliced(take, {choice}, take.name + " seg" + std::to_string(segment + 1) + " " + seg.label + " shortened to " + seconds_text(remain_s));
}

std::vector<SpliceChoice> control_splices(const Take& take, double keep_s) {
    std::vector<SpliceChoice> choices;
    for (const mocapseg::TruthSegment& seg : take.truth.segments) {
        const long length = seg.end_frame - seg.start_frame + 1;
        SpliceSearch search;
        search.first = seg.start_frame - 1;
        search.last = seg.end_frame - 1;
        search.guard = frames_of(0.25, take.fps) + blend_half(take.fps);
        search.min_removed = frames_of(0.5, take.fps);
        search.max_removed = length - frames_of(keep_s, take.fps);
        if (search.max_removed < search.min_removed) continue;
        const SpliceChoice choice = find_splice(take, search);
        if (choice.p >= 0) choices.push_back(choice);
    }
    return choices;
}

std::vector<int> arm_bones(const mocapseg::Skeleton& skeleton) {
    std::vector<int> bones;
    for (const char* side : {"l", "r"})
        for (const char* part : {"clavicle", "humerus", "radius", "wrist", "hand", "fingers", "thumb"})
            bones.push_back(bone(skeleton, std::string(side) + part));
    return bones;
}

Take grafted(const Take& legs, long from, long to, const Take& arms, long arms_from, const std::string& arm_label,
             const std::string& name, double fade_s) {
    if (legs.skeleton->bones.size() != arms.skeleton->bones.size() || legs.motion.offsets != arms.motion.offsets)
        throw std::runtime_error(name + ": the arms come from a skeleton of another layout");
    if (arms_from < 0 || arms_from + (to - from) >= arms.motion.values.rows())
        throw std::runtime_error(name + ": the arms take is too short");
    const int segment = segment_at(legs.truth, from + 1);
    if (segment < 0 || segment != segment_at(legs.truth, to + 1))
        throw std::runtime_error(name + ": the graft must lie inside one labelled segment");
    const long fade = std::max(1L, frames_of(fade_s, legs.fps));
    if (to - from + 1 < 2 * fade) throw std::runtime_error(name + ": the graft is shorter than its two fades");
    Take result = legs;
    result.name = name;
    const std::vector<int> bones = arm_bones(*legs.skeleton);
    for (long t = from; t <= to; ++t) {
        const double u = std::min({1.0, (static_cast<double>(t - from) + 0.5) / static_cast<double>(fade),
                                   (static_cast<double>(to - t) + 0.5) / static_cast<double>(fade)});
        result.motion.values.row(t) = blend(legs, legs.motion.values.row(t), arms.motion.values.row(arms_from + (t - from)), smoothstep(u), bones);
    }
    // Truth: a cut in the middle of each fade, the walk's segment split in three.
    const mocapseg::TruthSegment walk = legs.truth.segments[static_cast<std::size_t>(segment)];
    const long half = std::max(frames_of(0.25, legs.fps), fade / 2);
    const long in = from + fade / 2, out = to + 1 - fade / 2;
    const std::string both = walk.label + "+" + arm_label;
    result.truth.cuts.push_back({in - half, in, in + half, walk.label});
    result.truth.cuts.push_back({out - half, out, out + half, both});
    std::sort(result.truth.cuts.begin(), result.truth.cuts.end(),
              [](const mocapseg::TruthCut& x, const mocapseg::TruthCut& y) { return x.most_likely < y.most_likely; });
    auto& segments = result.truth.segments;
    segments.erase(segments.begin() + segment);
    segments.insert(segments.begin() + segment, {{walk.label, walk.start_frame, in}, {both, in + 1, out}, {walk.label, out + 1, walk.end_frame}});
    return result;
}

std::vector<Eigen::Vector3d> bone_ends(const mocapseg::Skeleton& skeleton, const double* values, const std::vector<int>& offsets,
                                       bool degrees) {
    const auto rotation = [](const std::string& order, const Eigen::Vector3d& angles, bool in_degrees) {
        std::vector<int> axes;
        double ordered[3];
        for (const char c : order) {
            axes.push_back(c - 'X');
            ordered[axes.size() - 1] = angles[c - 'X'];
        }
        return mocapseg::quaternion_from_euler(axes, ordered, in_degrees).toRotationMatrix();
    };
    const std::size_t n = skeleton.bones.size();
    std::vector<Eigen::Matrix3d> global(n);
    std::vector<Eigen::Vector3d> ends(n, Eigen::Vector3d::Zero());
    std::vector<int> order{0};   // parents before children
    for (std::size_t i = 0; i < order.size(); ++i)
        for (const int child : skeleton.bones[static_cast<std::size_t>(order[i])].children) order.push_back(child);
    for (const int b : order) {
        const mocapseg::Bone& bone = skeleton.bones[static_cast<std::size_t>(b)];
        const double* v = values + offsets[static_cast<std::size_t>(b)];
        std::vector<int> dof;
        const std::vector<int> axes = rotation_axes(bone, &dof);
        std::vector<double> angles;
        for (const int d : dof) angles.push_back(v[d]);
        const Eigen::Matrix3d motion = mocapseg::quaternion_from_euler(axes, angles.data(), degrees).toRotationMatrix();
        const Eigen::Matrix3d axis =
            rotation(bone.axis_order, b == 0 ? skeleton.root_orientation : bone.axis, skeleton.degrees);
        const Eigen::Matrix3d local = axis * motion * axis.transpose();
        if (b == 0) {
            global[0] = local;
            ends[0] = skeleton.root_position;
            for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
                const int channel = static_cast<int>(bone.dofs[d]);   // tx, ty, tz are 0, 1, 2
                if (channel <= 2) ends[0][channel] = v[d];
            }
            continue;
        }
        global[static_cast<std::size_t>(b)] = global[static_cast<std::size_t>(bone.parent)] * local;
        ends[static_cast<std::size_t>(b)] =
            ends[static_cast<std::size_t>(bone.parent)] + bone.length * global[static_cast<std::size_t>(b)] * bone.direction;
    }
    return ends;
}

double torso_radius(const mocapseg::Skeleton& skeleton) {
    const auto& l = skeleton.bones[static_cast<std::size_t>(bone(skeleton, "lhipjoint"))];
    const auto& r = skeleton.bones[static_cast<std::size_t>(bone(skeleton, "rhipjoint"))];
    return 1.2 * 0.5 * (l.length * l.direction - r.length * r.direction).norm();
}

double leg_radius(const mocapseg::Skeleton& skeleton) { return 0.5 * torso_radius(skeleton); }

std::vector<double> beyond_limits(const Take& take, long row) {
    const mocapseg::Skeleton& s = *take.skeleton;
    const double unit = take.motion.degrees == s.degrees ? 1.0 : (take.motion.degrees ? pi / 180 : 180 / pi);
    std::vector<double> beyond(static_cast<std::size_t>(take.motion.values.cols()), 0.0);
    for (std::size_t b = 0; b < s.bones.size(); ++b)
        for (std::size_t d = 0; d < s.bones[b].limits.size() && d < s.bones[b].dofs.size(); ++d) {
            const int v = take.motion.offsets[b] + static_cast<int>(d);
            const double value = take.motion.values(row, v) * unit;
            beyond[static_cast<std::size_t>(v)] = std::max({0.0, s.bones[b].limits[d].first - value, value - s.bones[b].limits[d].second});
        }
    return beyond;
}

Plausibility check_plausibility(const Take& take, long from, long to) {
    const mocapseg::Skeleton& s = *take.skeleton;
    const int thorax = bone(s, "thorax");
    std::vector<int> hands, legs;
    for (const char* side : {"l", "r"}) {
        for (const char* part : {"wrist", "hand", "fingers", "thumb"}) hands.push_back(bone(s, std::string(side) + part));
        for (const char* part : {"femur", "tibia"}) legs.push_back(bone(s, std::string(side) + part));
    }
    Plausibility result;
    result.hand_to_torso = result.hand_to_legs = 1e300;
    double worst = 0;
    for (long t = from; t <= to; ++t) {
        const Eigen::VectorXd row = take.motion.values.row(t).transpose();
        const std::vector<Eigen::Vector3d> ends = bone_ends(s, row.data(), take.motion.offsets, take.motion.degrees);
        for (const int h : hands) {
            const Eigen::Vector3d& p = ends[static_cast<std::size_t>(h)];
            result.hand_to_torso = std::min(result.hand_to_torso, distance_to_segment(p, ends[0], ends[static_cast<std::size_t>(thorax)]));
            for (const int l : legs) {
                const int parent = s.bones[static_cast<std::size_t>(l)].parent;
                result.hand_to_legs = std::min(result.hand_to_legs, distance_to_segment(p, ends[static_cast<std::size_t>(parent)],
                                                                                         ends[static_cast<std::size_t>(l)]));
            }
        }
        const std::vector<double> beyond = beyond_limits(take, t);
        for (std::size_t v = 0; v < beyond.size(); ++v) {
            if (beyond[v] <= 1e-6) continue;
            ++result.limit_violations;
            if (beyond[v] <= worst) continue;
            worst = beyond[v];
            char amount[32];
            std::snprintf(amount, sizeof amount, " %.1f beyond", worst);
            result.worst_limit = value_name(s, take.motion.offsets, v) + amount;
        }
    }
    return result;
}

Take decimated(const Take& take, int step) {
    std::vector<long> rows;
    for (long r = 0; r < take.motion.values.rows(); r += step) rows.push_back(r);
    Take result = select_rows(take, rows, take.name + " at " + std::to_string(std::lround(take.fps / step)) + " fps");
    result.fps = take.fps / step;
    const auto frames = [&](long b) {   // as map_truth: rows before boundary b
        return static_cast<long>(std::lower_bound(rows.begin(), rows.end(), b) - rows.begin());
    };
    for (const long mark : take.marks) result.marks.push_back(frames(mark));
    return result;
}

Take retimed(const Take& take, double tempo) {
    if (!(tempo > 0)) throw std::invalid_argument(take.name + ": a tempo must be positive");
    Take result = take;
    result.name += " at tempo " + number_text(tempo);
    result.fps = take.fps * tempo;
    return result;
}

std::string describe(const Splice& s) {
    const auto ratio = [](double x, double of) { return of > 0 ? x / of : 0.0; };
    char text[256];
    std::snprintf(text, sizeof text,
                  "-%ld frames at %ld; largest at the join / the segment's median (95th percentile): pose step %.2f (%.2f), "
                  "velocity change %.2f (%.2f), root step %.2f (%.2f)",
                  s.removed, s.boundary, ratio(s.step, s.typical_step), ratio(s.step, s.high_step),
                  ratio(s.velocity_change, s.typical_velocity_change), ratio(s.velocity_change, s.high_velocity_change),
                  ratio(s.root_step, s.typical_root_step), ratio(s.root_step, s.high_root_step));
    return text;
}

namespace {

struct GraftSpec {
    const char* legs;       // recording and segment index of the walk
    std::size_t walk;
    const char* arms;       // recording and segment index of the arm behaviour
    std::size_t arm_behaviour;
};

// Walks (and a jog) under the arms of a punch, a clap or arm circles of the same subject.
const GraftSpec graft_specs[] = {
    {"86_01", 2, "86_01", 3},   // walk 1151-1980 with the punch 1981-2500
    {"86_01", 4, "86_09", 2},   // walk 2501-3200 with the clap 2161-2830
    {"86_09", 0, "86_01", 6},   // walk 1-1020 with the punch 4066-4579
    {"86_09", 4, "86_09", 2},   // walk 3671-4794 with the clap
    {"14_14", 1, "14_14", 4},   // jog 457-1044 with the arm circles 2281-3576
};

const Take& take_of(const std::vector<Take>& takes, const std::string& recording) {
    for (const Take& t : takes)
        if (t.recording == recording && t.name == recording) return t;
    throw std::runtime_error("no development recording " + recording);
}

std::string plausibility_note(const char* what, const Plausibility& p) {
    char text[200];
    std::snprintf(text, sizeof text, "%s: hands >= %.2f from the torso axis, >= %.2f from the legs' axes, %ld dof values out of limits%s%s",
                  what, p.hand_to_torso, p.hand_to_legs, p.limit_violations, p.worst_limit.empty() ? "" : ", worst ",
                  p.worst_limit.c_str());
    return text;
}

}  // namespace

std::vector<DerivedSet> make_sets(const std::vector<Take>& development) {
    std::vector<DerivedSet> sets;
    for (const double keep : {1.0, 1.5, 2.0, 3.0}) {
        DerivedSet set{"trimmed " + seconds_text(keep),
                       "each recording from " + seconds_text(keep) + " before its first most likely cut to " + seconds_text(keep) +
                           " after its last",
                       {}, true, {}};
        for (const Take& t : development) set.takes.push_back(trimmed(t, keep));
        sets.push_back(std::move(set));
    }
    for (const double remain : {1.5, 2.0, 3.0}) {
        DerivedSet set{"shortened to " + seconds_text(remain),
                       "each middle behaviour in turn spliced down to " + seconds_text(remain) +
                           " +-0.05 s at its best pose and velocity match, first and last 0.25 s kept",
                       {}, false, {}};
        for (const Take& t : development)
            for (std::size_t s = 1; s + 1 < t.truth.segments.size(); ++s) {
                set.takes.push_back(shortened(t, s, remain));
            }
        sets.push_back(std::move(set));
    }
    DerivedSet controls{"splice controls",
                        "one splice in each behaviour that keeps >= 4 s (0.5 s or more removed), same rule; truth only shifted",
                        {}, false, {}};
    DerivedSet twins{"unspliced twins", "the recordings as they are, false cuts counted near both ends of each stretch the controls remove",
                     {}, false, {}};
    for (const Take& t : development) {
        const std::vector<SpliceChoice> choices = control_splices(t);
        controls.takes.push_back(spliced(t, choices, t.name + " splice controls"));
        Take twin = t;
        twin.name = t.name + " unspliced";
        for (const SpliceChoice& c : choices) twin.marks.push_back(c.p), twin.marks.push_back(c.q);
        twins.takes.push_back(std::move(twin));
    }
    sets.push_back(std::move(controls));
    sets.push_back(std::move(twins));
    DerivedSet subtle{"subtle changes",
                      "the middle third of a walk (jog) with the arms of another behaviour, slerp-faded over 0.25 s; "
                      "kept when plausible (forward kinematics, limits)",
                      {}, false, {}};
    for (const GraftSpec& spec : graft_specs) {
        const Take& legs = take_of(development, spec.legs);
        const Take& arms = take_of(development, spec.arms);
        const mocapseg::TruthSegment& walk = legs.truth.segments.at(spec.walk);
        const mocapseg::TruthSegment& arm = arms.truth.segments.at(spec.arm_behaviour);
        const long length = walk.end_frame - walk.start_frame + 1, graft = length / 3;
        const long from = walk.start_frame - 1 + graft, to = from + graft - 1;
        const long arms_from = arm.start_frame - 1 + (arm.end_frame - arm.start_frame + 1 - graft) / 2;
        const std::string name = legs.name + " seg" + std::to_string(spec.walk + 1) + " " + walk.label + " with " + arms.name + " seg" +
                                 std::to_string(spec.arm_behaviour + 1) + " " + arm.label + " arms";
        Take take = grafted(legs, from, to, arms, arms_from, arm.label, name);
        const Plausibility result = check_plausibility(take, from, to);
        const Plausibility own_legs = check_plausibility(legs, from, to);
        const Plausibility own_arms = check_plausibility(arms, arms_from, arms_from + (to - from));
        // A recorded value beyond the ASF's limits is common in CMU data; a graft may not go farther.
        long added = 0;
        double farthest = 0;
        for (long t = from; t <= to; ++t) {
            const std::vector<double> mine = beyond_limits(take, t), walk_own = beyond_limits(legs, t),
                                      arm_own = beyond_limits(arms, arms_from + (t - from));
            for (std::size_t v = 0; v < mine.size(); ++v) {
                const double excess = mine[v] - std::max(walk_own[v], arm_own[v]);
                if (excess > 0.5) ++added;
                farthest = std::max(farthest, excess);
            }
        }
        const bool plausible =
            result.hand_to_torso >= torso_radius(*legs.skeleton) && result.hand_to_legs >= leg_radius(*legs.skeleton) && added == 0;
        char checks[240];
        std::snprintf(checks, sizeof checks,
                      " (hands must stay outside %.2f of the torso's axis and %.2f of the legs'; %ld values beyond the limits by more "
                      "than 0.5 deg farther than the frames they were made from, largest %.2f deg)",
                      torso_radius(*legs.skeleton), leg_radius(*legs.skeleton), added, farthest);
        subtle.notes.push_back(name + (plausible ? ": kept" : ": DROPPED, not plausible") + checks);
        subtle.notes.push_back("  " + plausibility_note("graft", result));
        subtle.notes.push_back("  " + plausibility_note("the walk as recorded", own_legs));
        subtle.notes.push_back("  " + plausibility_note("the arm source as recorded", own_arms));
        if (plausible) subtle.takes.push_back(std::move(take));
    }
    sets.push_back(std::move(subtle));
    const std::size_t at_120 = sets.size();
    for (std::size_t i = 0; i < at_120; ++i) {
        DerivedSet low{sets[i].name + " at 30 fps", "every 4th frame of \"" + sets[i].name + "\"", {}, sets[i].edge_cuts, {}};
        for (const Take& t : sets[i].takes) low.takes.push_back(decimated(t, 4));
        sets.push_back(std::move(low));
    }
    // A slower or faster performer: the take-edge stage's shortest piece, the penalty and every window
    // are durations, and a behaviour's end (rising from the last squat) lasts 1 / tempo times as long.
    const DerivedSet& trimmed_1_5 =
        *std::find_if(sets.begin(), sets.end(), [](const DerivedSet& s) { return s.name == "trimmed 1.5 s"; });
    for (const double tempo : {0.8, 1.25}) {
        const std::string at = " at tempo " + number_text(tempo),
                          read = " read at " + number_text(120 * tempo) + " fps instead of 120: the motion " + number_text(tempo) + " times as fast";
        DerivedSet four{"the four as recorded" + at, "the frames of the four recordings" + read, {}, false, {}};
        for (const Take& t : development) four.takes.push_back(retimed(t, tempo));
        DerivedSet trimmed{trimmed_1_5.name + at, "the frames of \"" + trimmed_1_5.name + "\"" + read, {}, true, {}};
        for (const Take& t : trimmed_1_5.takes) trimmed.takes.push_back(retimed(t, tempo));
        sets.push_back(std::move(four));
        sets.push_back(std::move(trimmed));
    }
    return sets;
}

std::vector<CaseSet> prepare(const std::vector<DerivedSet>& sets) {
    std::vector<CaseSet> prepared;
    for (const DerivedSet& set : sets) {
        CaseSet c{set.name, set.how, set.edge_cuts, false, {}};
        for (const Take& t : set.takes) {
            c.cases.push_back({t.name, t.recording, t.fps, features(t), t.truth, t.marks});
            c.marked = c.marked || !t.marks.empty();
        }
        prepared.push_back(std::move(c));
    }
    return prepared;
}

CaseScore score_case(const Case& c, const mocapseg::Options& options) {
    const mocapseg::Prediction prediction = mocapseg::to_prediction(mocapseg::segment(c.features, c.fps, options));
    const mocapseg::TrialMetrics m = mocapseg::evaluate_trial(prediction, c.truth);
    CaseScore s{m.accuracy, m.tolerant.f1, 0, 0, 0, 0};
    const long tolerance = frames_of(0.5, c.fps), near = frames_of(1.0, c.fps);
    // As the metrics do: a predicted cut at frame f is the boundary f - 1.
    const auto found = [&](const mocapseg::TruthCut& cut) {
        return std::any_of(prediction.cuts.begin(), prediction.cuts.end(), [&](long f) {
            return f - 1 >= cut.first() - tolerance && f - 1 <= cut.last() + tolerance;
        });
    };
    if (!c.truth.cuts.empty()) {
        const auto [first, last] = std::minmax_element(c.truth.cuts.begin(), c.truth.cuts.end(),
                                                       [](const auto& a, const auto& b) { return a.most_likely < b.most_likely; });
        s.edge_cuts = first == last ? 1 : 2;
        s.edge_found = found(*first) + (first == last ? 0 : found(*last));
    }
    for (const long f : prediction.cuts) {
        const bool near_mark = std::any_of(c.marks.begin(), c.marks.end(), [&](long mark) { return std::abs(f - 1 - mark) <= near; });
        const bool true_cut = std::any_of(c.truth.cuts.begin(), c.truth.cuts.end(), [&](const mocapseg::TruthCut& cut) {
            return f - 1 >= cut.first() - tolerance && f - 1 <= cut.last() + tolerance;
        });
        s.false_cuts += !true_cut;
        s.false_near_marks += near_mark && !true_cut;
    }
    return s;
}

std::vector<SetScore> score(const std::vector<CaseSet>& sets, const mocapseg::Options& options) {
    std::vector<SetScore> scores;
    for (const CaseSet& set : sets) {
        SetScore s;
        for (const Case& c : set.cases) s.cases.push_back(score_case(c, options));
        scores.push_back(std::move(s));
    }
    return scores;
}

Summary summarize(const CaseSet& set, const SetScore& score) {
    Summary s;
    const auto mean = [](const std::vector<double>& v) {
        double sum = 0;
        for (const double x : v) sum += x;
        return v.empty() ? std::nan("") : sum / static_cast<double>(v.size());
    };
    std::vector<double> a86, f86, aex, fex;
    for (const std::string& recording : development_recordings) {
        std::vector<double> a, f;
        long found = 0, edges = 0;
        for (std::size_t i = 0; i < set.cases.size(); ++i)
            if (set.cases[i].recording == recording) {
                a.push_back(score.cases[i].accuracy);
                f.push_back(score.cases[i].f1);
                found += score.cases[i].edge_found;
                edges += score.cases[i].edge_cuts;
                s.false_cuts += score.cases[i].false_cuts;
                s.false_near_marks += score.cases[i].false_near_marks;
            }
        if (a.empty()) continue;
        s.recordings.push_back(recording);
        s.accuracy.push_back(mean(a));
        s.f1.push_back(mean(f));
        s.edge_found.push_back(found);
        s.edge_cuts.push_back(edges);
        s.all_edge_found += found;
        s.all_edge_cuts += edges;
        (source_of(recording) == "subject 86" ? a86 : aex).push_back(s.accuracy.back());
        (source_of(recording) == "subject 86" ? f86 : fex).push_back(s.f1.back());
    }
    s.cases = static_cast<long>(set.cases.size());
    s.accuracy_86 = mean(a86), s.f1_86 = mean(f86), s.accuracy_exercise = mean(aex), s.f1_exercise = mean(fex);
    s.mean_accuracy = mean(s.accuracy), s.mean_f1 = mean(s.f1);
    return s;
}

void print_tables(const std::vector<CaseSet>& sets, const std::vector<SetScore>& scores) {
    for (std::size_t i = 0; i < sets.size(); ++i) {
        const CaseSet& set = sets[i];
        const Summary s = summarize(set, scores[i]);
        std::printf("\nDerived set \"%s\" (%ld takes): %s\n\n", set.name.c_str(), s.cases, set.how.c_str());
        std::printf("| recording | takes | A | F1 at 0.5 s |%s%s\n|---|---|---|---|%s%s\n", set.edge_cuts ? " first/last cuts found |" : "",
                    set.marked ? " false cuts (within 1 s of a mark) |" : "", set.edge_cuts ? "---|" : "", set.marked ? "---|" : "");
        for (std::size_t r = 0; r < s.recordings.size(); ++r) {
            long takes = 0, false_cuts = 0, near_marks = 0;
            for (std::size_t c = 0; c < set.cases.size(); ++c)
                if (set.cases[c].recording == s.recordings[r])
                    ++takes, false_cuts += scores[i].cases[c].false_cuts, near_marks += scores[i].cases[c].false_near_marks;
            std::printf("| %s | %ld | %.3f | %.3f |", s.recordings[r].c_str(), takes, s.accuracy[r], s.f1[r]);
            if (set.edge_cuts) std::printf(" %ld / %ld |", s.edge_found[r], s.edge_cuts[r]);
            if (set.marked) std::printf(" %ld (%ld) |", false_cuts, near_marks);
            std::printf("\n");
        }
        std::printf("| subject 86 mean | | %.3f | %.3f |%s%s\n", s.accuracy_86, s.f1_86, set.edge_cuts ? " |" : "", set.marked ? " |" : "");
        std::printf("| exercise mean | | %.3f | %.3f |%s%s\n", s.accuracy_exercise, s.f1_exercise, set.edge_cuts ? " |" : "",
                    set.marked ? " |" : "");
        std::printf("| **mean** | %ld | **%.3f** | **%.3f** |", s.cases, s.mean_accuracy, s.mean_f1);
        if (set.edge_cuts)
            std::printf(" **%ld / %ld (%.0f %%)** |", s.all_edge_found, s.all_edge_cuts, 100.0 * static_cast<double>(s.all_edge_found) /
                                                                                         static_cast<double>(std::max(1L, s.all_edge_cuts)));
        if (set.marked) std::printf(" **%ld (%ld)** |", s.false_cuts, s.false_near_marks);
        std::printf("\n");
    }
}

namespace {

/// A file written through stdio, each failure thrown with its path.
class Output {
public:
    explicit Output(const std::string& path) : path_(path), file_(std::fopen(path.c_str(), "wx")) {
        if (file_ == nullptr) throw std::runtime_error(path + ": cannot create (it may exist already)");
    }
    ~Output() {
        if (file_ != nullptr) std::fclose(file_);
    }
    Output(const Output&) = delete;
    Output& operator=(const Output&) = delete;
    template <class... Args> void print(const char* format, Args... args) {
        if (std::fprintf(file_, format, args...) < 0) throw std::runtime_error(path_ + ": write failed");
    }
    void close() {
        const int failed = std::fclose(file_);
        file_ = nullptr;
        if (failed != 0) throw std::runtime_error(path_ + ": write failed");
    }

private:
    std::string path_;
    std::FILE* file_;
};

}  // namespace

void write_amc(const Take& take, const std::string& path) {
    Output out(path);
    out.print(":FULLY-SPECIFIED\n%s\n", take.motion.degrees ? ":DEGREES" : ":RADIANS");
    for (Eigen::Index f = 0; f < take.motion.values.rows(); ++f) {
        out.print("%ld\n", static_cast<long>(f) + 1);
        for (const int b : take.motion.bones_present) {
            out.print("%s", take.skeleton->bones[static_cast<std::size_t>(b)].name.c_str());
            for (int v = take.motion.offsets[static_cast<std::size_t>(b)]; v < take.motion.offsets[static_cast<std::size_t>(b) + 1]; ++v)
                out.print(" %.10g", take.motion.values(f, v));
            out.print("\n");
        }
    }
    out.close();
}

std::vector<std::string> write_set(const DerivedSet& set, const std::string& folder) {
    namespace fs = std::filesystem;
    std::error_code ec;
    fs::create_directories(folder, ec);
    if (ec || !fs::is_directory(folder)) throw std::runtime_error(folder + ": cannot create the folder");
    if (!fs::is_empty(folder)) throw std::runtime_error(folder + ": not empty; name a new folder");
    std::vector<std::string> written;
    std::map<std::string, std::string> skeletons;   // target -> source
    Output cuts(folder + "/cuts.tsv"), labels(folder + "/labels.tsv");
    cuts.print("trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n");
    labels.print("trial\tsegment_index\tlabel\tstart_frame\tend_frame\n");
    for (const Take& take : set.takes) {
        const std::string stem = file_stem(take.name);
        written.push_back(folder + "/" + stem + ".amc");
        write_amc(take, written.back());
        skeletons[folder + "/" + take.recording.substr(0, take.recording.find('_')) + ".asf"] = take.asf;
        for (std::size_t c = 0; c < take.truth.cuts.size(); ++c) {
            const mocapseg::TruthCut& cut = take.truth.cuts[c];
            cuts.print("%s\t%zu\t%ld\t%ld\t%ld\t%s\n", stem.c_str(), c + 1, cut.earliest, cut.most_likely, cut.latest, cut.label_before.c_str());
        }
        for (std::size_t s = 0; s < take.truth.segments.size(); ++s) {
            const mocapseg::TruthSegment& seg = take.truth.segments[s];
            labels.print("%s\t%zu\t%s\t%ld\t%ld\n", stem.c_str(), s + 1, seg.label.c_str(), seg.start_frame, seg.end_frame);
        }
    }
    cuts.close();
    labels.close();
    written.push_back(folder + "/cuts.tsv");
    written.push_back(folder + "/labels.tsv");
    for (const auto& [target, source] : skeletons) {
        fs::copy_file(source, target, ec);
        if (ec) throw std::runtime_error(target + ": cannot copy the skeleton " + source + ": " + ec.message());
        written.push_back(target);
    }
    return written;
}

void print_how(const std::vector<DerivedSet>& sets) {
    std::printf("\nDerived sets: how they were made (tests/derived_sets.hpp)\n\n");
    for (const DerivedSet& set : sets) {
        std::printf("- %s (%zu takes): %s\n", set.name.c_str(), set.takes.size(), set.how.c_str());
        // Each join's largest value against the segment's median and its 95th percentile.
        std::vector<double> step, velocity, root, step_high, velocity_high, root_high;
        for (const Take& t : set.takes)
            for (const Splice& s : t.splices) {
                step.push_back(s.step / s.typical_step), step_high.push_back(s.step / s.high_step);
                velocity.push_back(s.velocity_change / s.typical_velocity_change);
                velocity_high.push_back(s.velocity_change / s.high_velocity_change);
                root.push_back(s.root_step / s.typical_root_step), root_high.push_back(s.root_step / s.high_root_step);
            }
        const auto largest = [](const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); };
        if (!step.empty())
            std::printf("  %zu splices, largest value in the blend / the segment's median (/ its 95th percentile), median and largest "
                        "over the splices: pose step %.2f, %.2f (%.2f, %.2f); velocity change %.2f, %.2f (%.2f, %.2f); "
                        "root step %.2f, %.2f (%.2f, %.2f)\n",
                        step.size(), median(step), largest(step), median(step_high), largest(step_high), median(velocity),
                        largest(velocity), median(velocity_high), largest(velocity_high), median(root), largest(root),
                        median(root_high), largest(root_high));
        for (const std::string& note : set.notes) std::printf("  %s\n", note.c_str());
    }
}

void print_sensitivity(const std::vector<CaseSet>& sets, const std::vector<SetScore>& defaults, const std::vector<Variant>& variants) {
    std::vector<std::string> options;   // in order of first appearance
    for (const Variant& v : variants)
        if (std::find(options.begin(), options.end(), v.option) == options.end()) options.push_back(v.option);
    std::printf("| set | default |");
    for (const std::string& option : options) {
        const char* separator = " (";
        std::printf(" %s", option.c_str());
        for (const Variant& v : variants)
            if (v.option == option) std::printf("%sx%g", separator, v.factor), separator = " / ";
        std::printf(") |");
    }
    std::printf(" largest F1 drop |\n|---|---|");
    for (std::size_t o = 0; o < options.size(); ++o) std::printf("---|");
    std::printf("---|\n");
    for (std::size_t i = 0; i < sets.size(); ++i) {
        const double base = summarize(sets[i], defaults[i]).mean_f1;
        double drop = 0;
        std::printf("| %s | %.3f |", sets[i].name.c_str(), base);
        for (const std::string& option : options) {
            const char* separator = " ";
            for (const Variant& v : variants)
                if (v.option == option) {
                    const double f1 = summarize(sets[i], v.scores[i]).mean_f1;
                    std::printf("%s%.3f", separator, f1);
                    separator = " / ";
                    drop = std::max(drop, base - f1);
                }
            std::printf(" |");
        }
        std::printf(" %.3f |\n", drop);
    }
}

}  // namespace derived
