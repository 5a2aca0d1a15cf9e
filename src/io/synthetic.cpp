// SPDX-License-Identifier: MIT
#include "mocapseg/io/synthetic.hpp"

#include "mocapseg/base/atomic_file.hpp"
#include "mocapseg/error.hpp"
#include "detail/math.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <streambuf>
#include <string_view>
#include <system_error>

namespace mocapseg {
namespace {

using detail::pi;

// Every value of an AMC frame, in the order the AMC lists them (the bone order of `bone_specs`).
enum Channel : int {
    root_tx, root_ty, root_tz, root_rx, root_ry, root_rz,
    lfemur_rx, lfemur_ry, lfemur_rz, ltibia_rx, lfoot_rx, lfoot_rz, ltoes_rx,
    rfemur_rx, rfemur_ry, rfemur_rz, rtibia_rx, rfoot_rx, rfoot_rz, rtoes_rx,
    lowerback_rx, lowerback_ry, lowerback_rz, upperback_rx, upperback_ry, upperback_rz,
    thorax_rx, thorax_ry, thorax_rz, lowerneck_rx, lowerneck_ry, lowerneck_rz,
    upperneck_rx, upperneck_ry, upperneck_rz, head_rx, head_ry, head_rz,
    lclavicle_ry, lclavicle_rz, lhumerus_rx, lhumerus_ry, lhumerus_rz, lradius_rx, lwrist_ry,
    lhand_rx, lhand_rz, lfingers_rx, lthumb_rx, lthumb_rz,
    rclavicle_ry, rclavicle_rz, rhumerus_rx, rhumerus_ry, rhumerus_rz, rradius_rx, rwrist_ry,
    rhand_rx, rhand_rz, rfingers_rx, rthumb_rx, rthumb_rz,
    channel_count
};
constexpr int first_rotation = root_rx;  // root translations get no angular noise
constexpr int root_dofs = 6;

using Frame = std::array<double, channel_count>;

struct Limit {
    double low = 0, high = 0;
};

// The bones and dofs of the CMU subject-86 skeleton with sizes of our own. All axes are 0 0 0, so at
// zero angles the figure stands with its arms hanging down: rx < 0 swings a limb forward (+z), a
// positive tibia rx bends the knee, a negative radius rx bends the elbow.
struct BoneSpec {
    std::string_view name;
    std::string_view parent;
    std::array<double, 3> direction;  // normalised when written
    double length;
    std::string_view dofs;            // as on the ASF dof line
    std::array<Limit, 3> limits;      // one per dof
};

constexpr std::array<BoneSpec, 30> bone_specs{{
    {"lhipjoint", "root", {1.0, -1.3, 0.35}, 2.5, "", {}},
    {"lfemur", "lhipjoint", {0.12, -1.0, 0.0}, 7.7, "rx ry rz", {{{-160, 20}, {-70, 70}, {-30, 70}}}},
    {"ltibia", "lfemur", {0.05, -1.0, 0.0}, 7.6, "rx", {{{-10, 170}}}},
    {"lfoot", "ltibia", {0.0, -0.3, 1.0}, 2.2, "rx rz", {{{-45, 90}, {-70, 20}}}},
    {"ltoes", "lfoot", {0.0, 0.0, 1.0}, 1.0, "rx", {{{-90, 20}}}},
    {"rhipjoint", "root", {-1.0, -1.3, 0.35}, 2.5, "", {}},
    {"rfemur", "rhipjoint", {-0.12, -1.0, 0.0}, 7.7, "rx ry rz", {{{-160, 20}, {-70, 70}, {-70, 30}}}},
    {"rtibia", "rfemur", {-0.05, -1.0, 0.0}, 7.6, "rx", {{{-10, 170}}}},
    {"rfoot", "rtibia", {0.0, -0.3, 1.0}, 2.2, "rx rz", {{{-45, 90}, {-20, 70}}}},
    {"rtoes", "rfoot", {0.0, 0.0, 1.0}, 1.0, "rx", {{{-90, 20}}}},
    {"lowerback", "root", {0.0, 1.0, 0.03}, 2.1, "rx ry rz", {{{-20, 45}, {-30, 30}, {-30, 30}}}},
    {"upperback", "lowerback", {0.0, 1.0, -0.02}, 2.1, "rx ry rz", {{{-20, 45}, {-30, 30}, {-30, 30}}}},
    {"thorax", "upperback", {0.0, 1.0, -0.04}, 2.1, "rx ry rz", {{{-20, 45}, {-30, 30}, {-30, 30}}}},
    {"lowerneck", "thorax", {0.0, 1.0, 0.12}, 1.5, "rx ry rz", {{{-20, 45}, {-30, 30}, {-30, 30}}}},
    {"upperneck", "lowerneck", {0.03, 1.0, -0.16}, 1.5, "rx ry rz", {{{-20, 45}, {-30, 30}, {-30, 30}}}},
    {"head", "upperneck", {0.01, 1.0, -0.07}, 1.6, "rx ry rz", {{{-20, 45}, {-30, 30}, {-30, 30}}}},
    {"lclavicle", "thorax", {1.0, 0.22, -0.06}, 3.3, "ry rz", {{{-20, 10}, {-10, 20}}}},
    {"lhumerus", "lclavicle", {0.0, -1.0, 0.0}, 5.6, "rx ry rz", {{{-180, 60}, {-90, 90}, {-30, 180}}}},
    {"lradius", "lhumerus", {0.0, -1.0, 0.0}, 3.2, "rx", {{{-170, 10}}}},
    {"lwrist", "lradius", {0.0, -1.0, 0.0}, 1.6, "ry", {{{-90, 90}}}},
    {"lhand", "lwrist", {0.0, -1.0, 0.0}, 0.65, "rx rz", {{{-90, 90}, {-45, 45}}}},
    {"lfingers", "lhand", {0.0, -1.0, 0.0}, 0.5, "rx", {{{-90, 10}}}},
    {"lthumb", "lwrist", {0.5, -0.85, 0.15}, 0.7, "rx rz", {{{-45, 45}, {-45, 45}}}},
    {"rclavicle", "thorax", {-1.0, 0.22, -0.06}, 3.3, "ry rz", {{{-10, 20}, {-20, 10}}}},
    {"rhumerus", "rclavicle", {0.0, -1.0, 0.0}, 5.6, "rx ry rz", {{{-180, 60}, {-90, 90}, {-180, 30}}}},
    {"rradius", "rhumerus", {0.0, -1.0, 0.0}, 3.2, "rx", {{{-170, 10}}}},
    {"rwrist", "rradius", {0.0, -1.0, 0.0}, 1.6, "ry", {{{-90, 90}}}},
    {"rhand", "rwrist", {0.0, -1.0, 0.0}, 0.65, "rx rz", {{{-90, 90}, {-45, 45}}}},
    {"rfingers", "rhand", {0.0, -1.0, 0.0}, 0.5, "rx", {{{-90, 10}}}},
    {"rthumb", "rwrist", {-0.5, -0.85, 0.15}, 0.7, "rx rz", {{{-45, 45}, {-45, 45}}}},
}};

constexpr int dof_count(std::string_view dofs) {
    if (dofs.empty()) return 0;
    int count = 1;
    for (char c : dofs) count += c == ' ';
    return count;
}

constexpr int total_dofs() {
    int total = root_dofs;
    for (const BoneSpec& bone : bone_specs) total += dof_count(bone.dofs);
    return total;
}
static_assert(total_dofs() == channel_count, "Channel must list every dof of bone_specs");

// --- Numbers ------------------------------------------------------------------------------------

// Appends `value` rounded to `decimals` (0..6) places, trailing zeros dropped. Integer arithmetic
// makes the text exact, fast and the same under every locale and standard library, and rounding
// to a few decimals hides last-bit differences between maths libraries.
void append_fixed(std::string& out, double value, int decimals) {
    static constexpr long long scales[] = {1, 10, 100, 1000, 10000, 100000, 1000000};
    const long long scale = scales[decimals];
    long long scaled = std::llround(value * static_cast<double>(scale));
    if (scaled < 0) {
        out += '-';
        scaled = -scaled;
    }
    char digits[24];
    const auto whole = std::to_chars(digits, digits + sizeof digits, scaled / scale);
    out.append(digits, whole.ptr);
    long long fraction = scaled % scale;
    if (fraction == 0) return;
    int places = decimals;
    while (fraction % 10 == 0) {
        fraction /= 10;
        --places;
    }
    out += '.';
    for (int i = places - 1; i >= 0; --i) {
        digits[i] = static_cast<char>('0' + fraction % 10);
        fraction /= 10;
    }
    out.append(digits, static_cast<std::size_t>(places));
}

void append_integer(std::string& out, long value) {
    char digits[24];
    const auto end = std::to_chars(digits, digits + sizeof digits, value);
    out.append(digits, end.ptr);
}

// --- Deterministic randomness: splitmix64, addressed by position so any frame can be drawn alone ---

std::uint64_t splitmix64_at(std::uint64_t stream, std::uint64_t index) {
    std::uint64_t z = stream + (index + 1) * 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1p-53; }

// --- Behaviours ---------------------------------------------------------------------------------

enum class Shape {
    sine,    // sin x
    raised,  // (1 - cos x) / 2: 0 at rest, 1 at the height of the movement
    pulse,   // max(sin x, 0)^2: one smooth push per cycle, rest for the other half
};

double shape_value(Shape shape, double x) {
    switch (shape) {
        case Shape::sine: return std::sin(x);
        case Shape::raised: return 0.5 * (1.0 - std::cos(x));
        case Shape::pulse: {
            const double s = std::sin(x);
            return s > 0 ? s * s : 0.0;
        }
    }
    return 0.0;
}

// channel += offset + amplitude * shape(harmonic * phase + phase_shift). Offsets are the pose,
// amplitudes the movement; only the latter vary between segments.
struct Term {
    Channel channel;
    double offset;
    double amplitude;
    Shape shape = Shape::sine;
    double phase_shift = 0.0;
    double harmonic = 1.0;
};

struct Pattern {
    double period_s;        // one cycle of the movement
    double speed;           // forward root speed, length units per second
    double turn_deg_s;      // heading change while moving, so a walk stays in the capture volume
    std::vector<Term> terms;
};

const Pattern& pattern(Behaviour behaviour) {
    using S = Shape;
    // Alternating leg swing with knees flexing ahead of the swing, arms in counter-phase.
    static const Pattern walk{1.1, 26.0, 12.0, {
        {root_ty, 17.0, 0.5, S::sine, 0.0, 2.0}, {root_rz, 0.0, 2.0},
        {lfemur_rx, -10.0, 20.0}, {rfemur_rx, -10.0, 20.0, S::sine, pi},
        {lfemur_rz, 2.0, 0.0}, {rfemur_rz, -2.0, 0.0},
        {ltibia_rx, 25.0, 20.0, S::sine, -0.75 * pi}, {rtibia_rx, 25.0, 20.0, S::sine, 0.25 * pi},
        {lfoot_rx, 0.0, 10.0, S::sine, 0.5 * pi}, {rfoot_rx, 0.0, 10.0, S::sine, -0.5 * pi},
        {lowerback_rx, 4.0, 0.0}, {lowerback_ry, 0.0, 5.0}, {thorax_ry, 0.0, -4.0},
        {head_rx, 2.0, 1.5, S::sine, 0.0, 2.0},
        {lhumerus_rx, 0.0, -20.0}, {rhumerus_rx, 0.0, 20.0},
        {lhumerus_rz, 8.0, 0.0}, {rhumerus_rz, -8.0, 0.0},
        {lradius_rx, -15.0, -8.0}, {rradius_rx, -15.0, 8.0},
    }};
    // Both legs crouch together (phase pi) and stretch in the air (phase 0), arms swing overhead.
    static const Pattern jump{1.2, 0.0, 0.0, {
        {root_ty, 17.0, -4.0, S::raised}, {root_ty, 0.0, 5.0, S::pulse, 0.5 * pi},
        {lfemur_rx, -5.0, -45.0, S::raised}, {rfemur_rx, -5.0, -45.0, S::raised},
        {ltibia_rx, 5.0, 80.0, S::raised}, {rtibia_rx, 5.0, 80.0, S::raised},
        {lfoot_rx, 0.0, -25.0, S::raised}, {rfoot_rx, 0.0, -25.0, S::raised},
        {lowerback_rx, 5.0, 20.0, S::raised}, {thorax_rx, 0.0, 8.0, S::raised},
        {head_rx, 0.0, -6.0, S::raised},
        {lhumerus_rx, -150.0, 140.0, S::raised}, {rhumerus_rx, -150.0, 140.0, S::raised},
        {lhumerus_rz, 15.0, 0.0}, {rhumerus_rz, -15.0, 0.0},
        {lradius_rx, -10.0, -20.0, S::raised}, {rradius_rx, -10.0, -20.0, S::raised},
    }};
    // Right and left fists in turn: the humerus lifts forward while the elbow straightens; legs still.
    static const Pattern punch{0.9, 0.0, 0.0, {
        {root_ty, 16.5, 0.2, S::sine, 0.0, 2.0},
        {lfemur_rx, -15.0, 0.0}, {rfemur_rx, -5.0, 0.0}, {lfemur_rz, 8.0, 0.0}, {rfemur_rz, -8.0, 0.0},
        {ltibia_rx, 22.0, 0.0}, {rtibia_rx, 15.0, 0.0},
        {rhumerus_rx, -30.0, -55.0, S::pulse}, {rradius_rx, -110.0, 100.0, S::pulse},
        {lhumerus_rx, -30.0, -55.0, S::pulse, pi}, {lradius_rx, -110.0, 100.0, S::pulse, pi},
        {rhumerus_rz, -20.0, 0.0}, {lhumerus_rz, 20.0, 0.0},
        {lowerback_rx, 8.0, 0.0}, {lowerback_ry, 0.0, 4.0}, {upperback_ry, 0.0, 6.0},
        {thorax_ry, 0.0, 12.0}, {head_ry, 0.0, -5.0},
    }};
    // One big right-leg swing per cycle on a straight left leg, arms out for balance.
    static const Pattern leg_kick{1.6, 0.0, 0.0, {
        {root_ty, 17.3, -0.5, S::pulse},
        {rfemur_rx, -10.0, -75.0, S::pulse}, {rtibia_rx, 10.0, 40.0, S::raised},
        {rfoot_rx, 0.0, 20.0, S::pulse},
        {lfemur_rx, -5.0, 0.0}, {lfemur_rz, 4.0, 0.0}, {ltibia_rx, 8.0, 0.0},
        {lowerback_rx, 0.0, -10.0, S::pulse}, {upperback_rx, 0.0, -5.0, S::pulse},
        {head_rx, 5.0, 3.0, S::pulse},
        {lhumerus_rz, 40.0, 10.0, S::pulse}, {rhumerus_rz, -40.0, -10.0, S::pulse},
        {lhumerus_rx, 0.0, -20.0}, {rhumerus_rx, 0.0, 15.0},
        {lradius_rx, -30.0, 0.0}, {rradius_rx, -30.0, 0.0},
    }};
    // Slow deep knee bends with the trunk leaning forward and the arms held out in front.
    static const Pattern squat{2.4, 0.0, 0.0, {
        {root_ty, 17.0, -7.0, S::raised},
        {lfemur_rx, -5.0, -85.0, S::raised}, {rfemur_rx, -5.0, -85.0, S::raised},
        {ltibia_rx, 5.0, 110.0, S::raised}, {rtibia_rx, 5.0, 110.0, S::raised},
        {lfoot_rx, 0.0, -25.0, S::raised}, {rfoot_rx, 0.0, -25.0, S::raised},
        {lowerback_rx, 5.0, 30.0, S::raised}, {thorax_rx, 0.0, 10.0, S::raised},
        {head_rx, 0.0, -10.0, S::raised},
        {lhumerus_rx, -80.0, -10.0, S::raised}, {rhumerus_rx, -80.0, -10.0, S::raised},
        {lhumerus_rz, 5.0, 0.0}, {rhumerus_rz, -5.0, 0.0},
        {lradius_rx, -5.0, 0.0}, {rradius_rx, -5.0, 0.0},
    }};
    // Both arms trace circles in front of the body (forward swing and abduction a quarter apart).
    static const Pattern arm_circle{1.5, 0.0, 0.0, {
        {root_ty, 17.2, 0.2, S::sine, 0.0, 2.0},
        {lhumerus_rx, -90.0, 70.0}, {lhumerus_rz, 60.0, 50.0, S::sine, 0.5 * pi},
        {rhumerus_rx, -90.0, 70.0}, {rhumerus_rz, -60.0, -50.0, S::sine, 0.5 * pi},
        {lradius_rx, -5.0, 0.0}, {rradius_rx, -5.0, 0.0},
        {upperback_rx, 3.0, 0.0}, {thorax_rx, 0.0, 4.0, S::sine, 0.0, 2.0}, {head_rx, 0.0, 3.0},
        {lfemur_rx, -3.0, 0.0}, {rfemur_rx, -3.0, 0.0}, {ltibia_rx, 4.0, 0.0}, {rtibia_rx, 4.0, 0.0},
    }};
    switch (behaviour) {
        case Behaviour::walk: return walk;
        case Behaviour::jump: return jump;
        case Behaviour::punch: return punch;
        case Behaviour::leg_kick: return leg_kick;
        case Behaviour::squat: return squat;
        case Behaviour::arm_circle: return arm_circle;
    }
    throw Error("unknown behaviour " + std::to_string(static_cast<int>(behaviour)));
}

const std::array<Behaviour, 6> all_behaviours{Behaviour::walk,     Behaviour::jump,  Behaviour::punch,
                                              Behaviour::leg_kick, Behaviour::squat, Behaviour::arm_circle};

// --- Timeline -----------------------------------------------------------------------------------

// Segment k (0-based) nominally covers frames [k L, (k+1) L) (0-based); the fade into it covers
// [k L - h, k L + h). Cut k exists when segment k keeps at least L/2 frames of its own.
struct Timeline {
    long segment_frames;   // L
    long half_fade;        // h
    long cut_count;
};

Timeline timeline(const SyntheticOptions& options) {
    validate(options);
    Timeline t{};
    t.segment_frames = std::lround(options.segment_seconds * options.fps);
    t.half_fade = std::max(1L, std::lround(0.5 * options.transition_seconds * options.fps));
    const long half_segment = t.segment_frames / 2;
    t.cut_count = options.frames >= half_segment ? (options.frames - half_segment) / t.segment_frames : 0;
    return t;
}

Behaviour behaviour_of_segment(const SyntheticOptions& options, long segment) {
    return options.sequence[static_cast<std::size_t>(segment) % options.sequence.size()];
}

// How one segment performs its behaviour: a little larger or smaller, faster or slower, shifted.
struct Style {
    double amplitude;
    double tempo;
    double phase;
    double turn_sign;
};

Style segment_style(std::uint64_t style_stream, long segment) {
    const auto draw = [&](int which) {
        return unit_interval(splitmix64_at(style_stream, static_cast<std::uint64_t>(segment) * 4 + which));
    };
    return Style{1.0 + 0.15 * (2.0 * draw(0) - 1.0), 1.0 + 0.08 * (2.0 * draw(1) - 1.0), 2.0 * pi * draw(2),
                 draw(3) < 0.5 ? -1.0 : 1.0};
}

double smoothstep(double x) { return x * x * (3.0 - 2.0 * x); }

class MotionGenerator {
public:
    explicit MotionGenerator(const SyntheticOptions& options)
        : options_(options),
          timeline_(timeline(options)),
          noise_stream_(splitmix64_at(options.seed, 0)),
          style_stream_(splitmix64_at(options.seed, 1)) {}

    /// The values of the next frame.
    const Frame& next() {
        const long frame = frame_++;
        const long L = timeline_.segment_frames;
        const long h = timeline_.half_fade;
        const long boundary = (frame + L / 2) / L;  // the nearest segment start
        const double from_boundary = static_cast<double>(frame) + 0.5 - static_cast<double>(boundary * L);
        long segment = std::min(frame / L, timeline_.cut_count);
        double weight_next = 0.0;
        if (boundary >= 1 && boundary <= timeline_.cut_count && std::abs(from_boundary) < static_cast<double>(h)) {
            segment = boundary - 1;
            weight_next = smoothstep((from_boundary + static_cast<double>(h)) / (2.0 * static_cast<double>(h)));
        }
        const double t = static_cast<double>(frame) / options_.fps;
        values_.fill(0.0);
        Motion motion = add_pose(segment, t, 1.0 - weight_next);
        if (weight_next > 0.0) {
            const Motion next = add_pose(segment + 1, t, weight_next);
            motion.speed += next.speed;
            motion.turn_deg_s += next.turn_deg_s;
        }
        move_root(motion);
        for (int c = first_rotation; c < channel_count; ++c)
            values_[c] += options_.noise_degrees * (2.0 * noise(frame, c) - 1.0);
        return values_;
    }

private:
    struct Motion {
        double speed;
        double turn_deg_s;
    };

    // Adds `weight` times segment's pose at time t to values_; returns its weighted root motion.
    Motion add_pose(long segment, double t, double weight) {
        const Pattern& p = pattern(behaviour_of_segment(options_, segment));
        const Style style = segment_style(style_stream_, segment);
        const double phase = 2.0 * pi * t / (p.period_s * style.tempo) + style.phase;
        for (const Term& term : p.terms) {
            const double movement = style.amplitude * term.amplitude *
                                    shape_value(term.shape, term.harmonic * phase + term.phase_shift);
            values_[term.channel] += weight * (term.offset + movement);
        }
        return Motion{weight * style.amplitude * p.speed, weight * style.turn_sign * p.turn_deg_s};
    }

    // Root translation and heading are integrated, so the figure walks along arcs.
    void move_root(const Motion& motion) {
        const double dt = 1.0 / options_.fps;
        heading_deg_ = std::remainder(heading_deg_ + motion.turn_deg_s * dt, 360.0);
        const double heading = heading_deg_ * pi / 180.0;
        x_ += motion.speed * std::sin(heading) * dt;
        z_ += motion.speed * std::cos(heading) * dt;
        values_[root_tx] += x_;
        values_[root_tz] += z_;
        values_[root_ry] += heading_deg_;
    }

    double noise(long frame, int channel) const {
        return unit_interval(
            splitmix64_at(noise_stream_, static_cast<std::uint64_t>(frame) * channel_count + static_cast<std::uint64_t>(channel)));
    }

    const SyntheticOptions& options_;
    Timeline timeline_;
    std::uint64_t noise_stream_;
    std::uint64_t style_stream_;
    long frame_ = 0;
    double x_ = 0.0, z_ = 0.0, heading_deg_ = 0.0;
    Frame values_{};
};

// --- Files --------------------------------------------------------------------------------------

// The AMC goes to its file as it is made, through an AtomicFile: bounded memory for any length.
class AtomicFileBuffer : public std::streambuf {
public:
    explicit AtomicFileBuffer(AtomicFile& file) : file_(file) {}

protected:
    std::streamsize xsputn(const char* data, std::streamsize size) override {
        file_.write(std::string_view(data, static_cast<std::size_t>(size)));
        return size;
    }
    int_type overflow(int_type c) override {
        if (!traits_type::eq_int_type(c, traits_type::eof())) {
            const char byte = traits_type::to_char_type(c);
            file_.write(std::string_view(&byte, 1));
        }
        return traits_type::not_eof(c);
    }

private:
    AtomicFile& file_;
};

}  // namespace

std::string behaviour_name(Behaviour behaviour) {
    switch (behaviour) {
        case Behaviour::walk: return "walk";
        case Behaviour::jump: return "jump";
        case Behaviour::punch: return "punch";
        case Behaviour::leg_kick: return "leg_kick";
        case Behaviour::squat: return "squat";
        case Behaviour::arm_circle: return "arm_circle";
    }
    throw Error("unknown behaviour " + std::to_string(static_cast<int>(behaviour)));
}

Behaviour parse_behaviour(const std::string& name) {
    std::string known;
    for (Behaviour behaviour : all_behaviours) {
        if (behaviour_name(behaviour) == name) return behaviour;
        known += (known.empty() ? "" : ", ") + behaviour_name(behaviour);
    }
    throw Error("unknown behaviour '" + name + "': expected one of " + known);
}

std::vector<Behaviour> default_sequence() {
    return {Behaviour::walk, Behaviour::jump, Behaviour::walk, Behaviour::punch, Behaviour::leg_kick, Behaviour::squat};
}

void validate(const SyntheticOptions& options) {
    const auto positive = [](double value, const char* what) {
        if (!(std::isfinite(value) && value > 0.0))
            throw Error(std::string("SyntheticOptions.") + what + " must be a positive number, found " +
                        std::to_string(value));
    };
    if (options.frames < 1)
        throw Error("SyntheticOptions.frames must be at least 1, found " + std::to_string(options.frames));
    positive(options.fps, "fps");
    positive(options.segment_seconds, "segment_seconds");
    positive(options.transition_seconds, "transition_seconds");
    if (!(std::isfinite(options.noise_degrees) && options.noise_degrees >= 0.0))
        throw Error("SyntheticOptions.noise_degrees must be >= 0, found " + std::to_string(options.noise_degrees));
    const long segment_frames = std::lround(options.segment_seconds * options.fps);
    const long fade_frames = 2 * std::max(1L, std::lround(0.5 * options.transition_seconds * options.fps));
    if (segment_frames <= fade_frames)
        throw Error("SyntheticOptions.segment_seconds must be longer than transition_seconds, found " +
                    std::to_string(segment_frames) + " frames per segment and " + std::to_string(fade_frames) +
                    " per transition");
    const std::size_t n = options.sequence.size();
    if (n < 2)
        throw Error("SyntheticOptions.sequence must hold at least two behaviours, found " + std::to_string(n));
    for (std::size_t i = 0; i < n; ++i)
        if (options.sequence[i] == options.sequence[(i + 1) % n])
            throw Error("SyntheticOptions.sequence must not repeat a behaviour in neighbouring places (it is cycled), "
                        "found " + behaviour_name(options.sequence[i]) + " at " + std::to_string(i) + " and " +
                        std::to_string((i + 1) % n));
    if (options.name.empty() || options.name.find_first_of("/\\") != std::string::npos)
        throw Error("SyntheticOptions.name must be a non-empty file name without slashes, found '" + options.name + "'");
}

std::vector<SyntheticCut> synthetic_cuts(const SyntheticOptions& options) {
    const Timeline t = timeline(options);
    std::vector<SyntheticCut> cuts;
    for (long k = 1; k <= t.cut_count; ++k) {
        const long start = k * t.segment_frames;  // 0-based first frame of segment k
        cuts.push_back(SyntheticCut{start - t.half_fade + 1, start, start + t.half_fade,
                                    behaviour_of_segment(options, k - 1), behaviour_of_segment(options, k)});
    }
    return cuts;
}

std::string synthetic_asf() {
    std::string asf =
        "# mocapseg synthetic skeleton: the bones and dofs of the CMU subject-86 skeleton, sizes of its own\n"
        ":version 1.10\n"
        ":name mocapseg-synthetic\n"
        ":units\n"
        "  mass 1.0\n"
        "  length 0.45\n"
        "  angle deg\n"
        ":documentation\n"
        "  Written by mocapseg::make_synthetic. All axes are 0 0 0: at zero angles the arms hang down.\n"
        ":root\n"
        "  order TX TY TZ RX RY RZ\n"
        "  axis XYZ\n"
        "  position 0 0 0\n"
        "  orientation 0 0 0\n"
        ":bonedata\n";
    int id = 0;
    for (const BoneSpec& bone : bone_specs) {
        asf += "  begin\n    id ";
        append_integer(asf, ++id);
        asf += "\n    name ";
        asf += bone.name;
        asf += "\n    direction";
        const auto& d = bone.direction;
        const double norm = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (double component : d) {
            asf += ' ';
            append_fixed(asf, component / norm, 6);
        }
        asf += "\n    length ";
        append_fixed(asf, bone.length, 6);
        asf += "\n    axis 0 0 0 XYZ\n";
        const int dofs = dof_count(bone.dofs);
        if (dofs > 0) {
            asf += "    dof ";
            asf += bone.dofs;
            asf += "\n    limits";
            for (int i = 0; i < dofs; ++i) {
                asf += i == 0 ? " (" : "\n           (";
                append_fixed(asf, bone.limits[static_cast<std::size_t>(i)].low, 1);
                asf += ' ';
                append_fixed(asf, bone.limits[static_cast<std::size_t>(i)].high, 1);
                asf += ')';
            }
            asf += '\n';
        }
        asf += "  end\n";
    }
    asf += ":hierarchy\n  begin\n";
    const auto add_children = [&](std::string_view parent) {
        std::string children;
        for (const BoneSpec& bone : bone_specs)
            if (bone.parent == parent) {
                children += ' ';
                children += bone.name;
            }
        if (children.empty()) return;
        asf += "    ";
        asf += parent;
        asf += children;
        asf += '\n';
    };
    add_children("root");
    for (const BoneSpec& bone : bone_specs) add_children(bone.name);
    asf += "  end\n";
    return asf;
}

void write_synthetic_amc(std::ostream& out, const SyntheticOptions& options) {
    MotionGenerator generator(options);
    struct Line {
        std::string_view bone;
        int first_channel;
        int count;
    };
    std::vector<Line> lines{{"root", 0, root_dofs}};
    int channel = root_dofs;
    for (const BoneSpec& bone : bone_specs) {
        const int dofs = dof_count(bone.dofs);
        if (dofs > 0) lines.push_back({bone.name, channel, dofs});
        channel += dofs;
    }

    std::string text = "# mocapseg synthetic motion: ";
    append_integer(text, options.frames);
    text += " frames at ";
    append_fixed(text, options.fps, 6);
    text += " fps, seed " + std::to_string(options.seed) + ", skeleton " + options.name + ".asf\n";
    text += ":FULLY-SPECIFIED\n:DEGREES\n";
    for (long frame = 1; frame <= options.frames; ++frame) {
        const Frame& values = generator.next();
        append_integer(text, frame);
        text += '\n';
        for (const Line& line : lines) {
            text += line.bone;
            for (int c = line.first_channel; c < line.first_channel + line.count; ++c) {
                text += ' ';
                append_fixed(text, values[static_cast<std::size_t>(c)], 4);
            }
            text += '\n';
        }
        // Flush in blocks of a few hundred kilobytes: bounded memory, few stream calls.
        if (text.size() > (1u << 18)) {
            out.write(text.data(), static_cast<std::streamsize>(text.size()));
            text.clear();
        }
    }
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

std::string synthetic_truth_tsv(const SyntheticOptions& options) {
    std::string tsv = "trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n";
    long index = 0;
    for (const SyntheticCut& cut : synthetic_cuts(options)) {
        tsv += options.name + '\t';
        append_integer(tsv, ++index);
        for (long frame : {cut.earliest, cut.most_likely, cut.latest}) {
            tsv += '\t';
            append_integer(tsv, frame);
        }
        tsv += '\t' + behaviour_name(cut.before) + '\n';
    }
    return tsv;
}

SyntheticRecording make_synthetic(const SyntheticOptions& options) {
    SyntheticRecording recording;
    recording.transitions = synthetic_cuts(options);
    for (const SyntheticCut& cut : recording.transitions) recording.cuts.push_back(cut.most_likely);
    recording.asf = synthetic_asf();
    std::ostringstream amc;
    write_synthetic_amc(amc, options);
    recording.amc = amc.str();
    recording.truth_tsv = synthetic_truth_tsv(options);
    return recording;
}

void write_synthetic_files(const std::string& directory, const SyntheticOptions& options) {
    validate(options);
    const std::filesystem::path dir(directory);
    std::error_code error;
    std::filesystem::create_directories(dir, error);
    if (error) throw Error(directory, "cannot create directory: " + error.message());
    write_file_atomically((dir / (options.name + ".asf")).string(), synthetic_asf());
    AtomicFile amc((dir / (options.name + ".amc")).string());
    AtomicFileBuffer buffer(amc);
    std::ostream out(&buffer);
    out.exceptions(std::ios::badbit);   // a failed write's mocapseg::Error reaches the caller
    write_synthetic_amc(out, options);
    amc.commit();
    write_file_atomically((dir / (options.name + "_truth.tsv")).string(), synthetic_truth_tsv(options));
}

}  // namespace mocapseg
