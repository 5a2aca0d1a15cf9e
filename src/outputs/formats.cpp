// SPDX-License-Identifier: MIT
#include "mocapseg/outputs/formats.hpp"

#include "mocapseg/detail/format.hpp"
#include "detail/text_scan.hpp"

#include <nlohmann/json.hpp>

#include <cmath>
#include <sstream>
#include <variant>

namespace mocapseg {

using detail::fixed;
using detail::shortest;

std::string to_json(const Segmentation& r, const std::vector<Parameter>& parameters, const std::string& input,
                    const StageTimes* timing) {
    nlohmann::ordered_json j;
    j["input"] = input;
    j["frames"] = r.frames;
    j["fps"] = r.fps;
    j["clips"] = r.clips;
    j["parameters"] = nlohmann::ordered_json::object();
    for (const Parameter& p : parameters) std::visit([&](auto value) { j["parameters"][p.key] = value; }, p.value);
    j["cuts"] = nlohmann::ordered_json::array();
    for (const Cut& c : r.cuts) {
        nlohmann::ordered_json cut = {{"frame", c.frame}, {"time_s", c.time_s}};
        if (!std::isnan(c.score)) cut["score"] = c.score;   // the paper's method gives none
        j["cuts"].push_back(cut);
    }
    j["segments"] = nlohmann::ordered_json::array();
    for (const Segment& s : r.segments) {
        nlohmann::ordered_json segment{{"start_frame", s.start_frame}, {"end_frame", s.end_frame}, {"start_s", s.start_s},
                                       {"end_s", s.end_s}};
        if (s.cluster >= 0) segment["cluster"] = s.cluster;   // the kernel method clusters nothing
        segment["behaviour"] = s.behaviour;
        j["segments"].push_back(segment);
    }
    j["behaviours"] = nlohmann::ordered_json::array();
    for (const BehaviourTotal& b : behaviour_totals(r))
        j["behaviours"].push_back({{"id", b.id},
                                   {"name", behaviour_name(r, b.id)},
                                   {"segments", b.segments},
                                   {"frames", b.frames},
                                   {"seconds", b.seconds}});
    if (timing) {
        for (const Stage stage : all_stages)
            if (timing->ran(stage)) j["timing_ms"][stage_key(stage)] = (*timing)[stage];
        j["timing_ms"]["total"] = timing->total();
    }
    // File names need not be UTF-8, JSON must be: such bytes become U+FFFD rather than an exception.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

std::string to_csv(const Segmentation& r) {
    std::string out = "start_frame,end_frame,start_s,end_s,cluster,behaviour\n";
    for (const Segment& s : r.segments)
        out += std::to_string(s.start_frame) + "," + std::to_string(s.end_frame) + "," + fixed(s.start_s, 4) + "," +
               fixed(s.end_s, 4) + "," + std::to_string(s.cluster) + "," + std::to_string(s.behaviour) + "\n";
    return out;
}

std::string to_text(const Segmentation& r, const std::string& input) {
    std::ostringstream out;
    // A file name may hold any byte but '/' and NUL: control characters are shown as \xNN, so that
    // a name cannot break the line or drive the terminal.
    out << text::shown(input, input.size()) << ": " << r.frames << " frames at " << shortest(r.fps) << " fps, " << r.clips << " clips, " << r.segments.size()
        << " segments\n";
    for (std::size_t i = 0; i < r.segments.size(); ++i) {
        const Segment& s = r.segments[i];
        out << "  segment " << i + 1 << "  frames " << s.start_frame << "-" << s.end_frame << "  " << fixed(s.start_s, 2)
            << "-" << fixed(s.end_s, 2) << " s" << (s.cluster >= 0 ? "  cluster " + std::to_string(s.cluster) : "")
            << (s.behaviour >= 0 ? "  behaviour " + behaviour_name(r, s.behaviour) : "") << "\n";
    }
    return out.str();
}

std::string to_labels(const Segmentation& r) {
    std::string out;
    for (const Segment& s : r.segments)
        out += fixed(s.start_s, 6) + "\t" + fixed(s.end_s, 6) + "\t" + segment_name(r, s) + "\n";
    return out;
}

}  // namespace mocapseg
