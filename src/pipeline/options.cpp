// SPDX-License-Identifier: MIT
#include "mocapseg/pipeline/options.hpp"

#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <type_traits>

namespace mocapseg {

const char* method_name(Method method) { return method == Method::paper ? "paper" : "kernel"; }

namespace {

int clips_of(double seconds, double clip_seconds) { return static_cast<int>(std::lround(seconds / clip_seconds)); }
// Rounded up, for a least length: "at least 1 s" must not allow 0.9 s.
long clips_at_least(double seconds, double clip_seconds) { return static_cast<long>(std::ceil(seconds / clip_seconds - 1e-9)); }

}  // namespace

KernelClips kernel_clips(const Options& options, double fps) {
    const KernelOptions& k = options.kernel;
    KernelClips c;
    // At least 2 frames, so that a clip has a direction of motion for Algorithm 1.
    const double frames = std::round(k.clip_duration * fps);
    if (!(frames <= 1e5)) throw Error("a clip of " + detail::exact(k.clip_duration) + " s at " +
                                            detail::exact(fps) + " fps is longer than 100000 frames");
    c.clip_length = std::max(2, static_cast<int>(frames));
    c.clip_seconds = c.clip_length / fps;
    c.pose_window = std::max(1, clips_of(k.pose_window, c.clip_seconds));
    const ChangePointOptions& p = options.change_points;
    c.change_points.min_clips = std::max(1L, clips_at_least(p.min_segment, c.clip_seconds));
    c.change_points.max_clips = std::max<Eigen::Index>(2 * c.change_points.min_clips, clips_of(p.max_segment, c.clip_seconds));
    c.change_points.penalty = p.penalty / c.clip_seconds;
    c.cycles.longest = clips_of(options.cycles.longest, c.clip_seconds);
    c.cycles.similarity = options.cycles.similarity;
    c.transitions.longest = clips_of(options.transitions.longest, c.clip_seconds);
    c.placement.window = clips_of(options.placement.window, c.clip_seconds);
    c.placement.guard = clips_of(options.placement.guard, c.clip_seconds);
    c.placement.separation = options.placement.separation;
    // A piece the take's ends lose is a segment: never shorter than the shortest segment.
    c.edges.shortest = std::max<Eigen::Index>(c.change_points.min_clips, clips_at_least(options.edges.shortest, c.clip_seconds));
    c.edges.longest = clips_of(options.edges.longest, c.clip_seconds);
    c.edges.contrast = options.edges.contrast;
    // An interruption is a segment too; its flanks are measured in shortest segments, and "steady" is
    // "recurs" as the cycle merge judges it.
    const InterruptionOptions& i = options.interruptions;
    c.interruptions.shortest = std::max<Eigen::Index>(c.change_points.min_clips, clips_at_least(i.shortest, c.clip_seconds));
    c.interruptions.longest = clips_of(i.longest, c.clip_seconds);
    c.interruptions.flank = std::max<Eigen::Index>(c.change_points.min_clips, clips_at_least(i.flank, c.clip_seconds));
    c.interruptions.block = c.change_points.min_clips;
    c.interruptions.steady = options.cycles.similarity;
    c.interruptions.contrast = i.contrast;
    c.score.window = std::max(1, clips_of(options.score.window, c.clip_seconds));
    c.score.floor = options.score.floor;
    const Eigen::Index width = std::max<Eigen::Index>(c.change_points.max_clips - 1, 2 * c.score.window - 1);
    // The band holds clips x width floats: 100000 is far beyond any use (a 3600 s segment at 0.125 s clips is 28800).
    if (width > 100000)
        throw Error("the longest segment (" + detail::exact(p.max_segment) +
                          " s) or score window is more than 100000 clips of " + detail::shortest(c.clip_seconds) + " s");
    c.band_width = static_cast<int>(width);
    return c;
}

namespace {

bool method_uses(Method method, const char* key) {
    Options options;
    options.method = method;
    bool found = false;
    Options::method_fields(options, [&](const auto&, const OptionField& field) {
        found = found || std::strcmp(field.key, key) == 0;
    });
    return found;
}

// Whether `value`, of the field `key` of Options, differs from that field's default.
template <class T>
bool differs_from_default(const T& value, const char* key) {
    static const Options defaults;
    bool differs = false;
    Options::fields(defaults, [&](const auto& default_value, const OptionField& field) {
        if constexpr (std::is_same_v<std::decay_t<decltype(default_value)>, T>)
            if (std::strcmp(field.key, key) == 0) differs = !(value == default_value);
    });
    return differs;
}

}  // namespace

std::optional<Method> method_of(const OptionField& field) {
    const bool kernel = method_uses(Method::kernel, field.key);
    if (kernel == method_uses(Method::paper, field.key)) return std::nullopt;
    return kernel ? Method::kernel : Method::paper;
}

Method method_for(std::optional<Method> chosen, const std::function<bool(const OptionField&)>& is_set) {
    std::map<Method, std::string> set;   // the first option set of each method's own
    const Options defaults;
    Options::fields(defaults, [&](const auto&, const OptionField& field) {
        const std::optional<Method> method = method_of(field);
        if (method && is_set(field)) set.emplace(*method, field.key);
    });
    for (const auto& [method, key] : set)
        if (chosen && method != *chosen)
            throw OptionError("option '" + key + "' belongs to the " + method_name(method) + " method, not to the " +
                              method_name(*chosen) + " method chosen by option 'method': leave it out or choose the " +
                              method_name(method) + " method");
    if (set.size() > 1)
        throw OptionError("option '" + set[Method::paper] + "' belongs to the paper method and option '" +
                          set[Method::kernel] + "' to the kernel method: give the options of one method");
    if (chosen) return *chosen;
    return set.empty() ? defaults.method : set.begin()->first;
}

void validate(const Options& options, OtherMethodOptions other) {
    Options::fields(options, [&](const auto& value, const OptionField& field) {
        const std::optional<Method> owner = method_of(field);
        if (!owner || *owner == options.method) return detail::check_option(field, value);
        if (other == OtherMethodOptions::ignore || !differs_from_default(value, field.key)) return;
        throw OptionError("option '" + std::string(field.key) + "' (" + field.name + ") belongs to the " +
                          method_name(*owner) + " method, which the " + method_name(options.method) +
                          " method chosen by option 'method' would ignore: leave it at its default or choose the " +
                          method_name(*owner) + " method");
    });
}

std::vector<Parameter> parameters(const Options& options) {
    std::vector<Parameter> list{{"method", std::string(method_name(options.method))}};
    Options::method_fields(options, [&list](const auto& value, const OptionField& field) {
        using T = std::decay_t<decltype(value)>;
        if constexpr (std::is_floating_point_v<T>) list.push_back({field.key, static_cast<double>(value)});
        else if constexpr (std::is_unsigned_v<T>) list.push_back({field.key, static_cast<unsigned long long>(value)});
        else list.push_back({field.key, static_cast<long long>(value)});
    });
    return list;
}

}  // namespace mocapseg
