// SPDX-License-Identifier: MIT
#include "mocapseg/outputs/report.hpp"

#include "mocapseg/detail/format.hpp"
#include "mocapseg/error.hpp"
#include "mocapseg/stages/label_runs.hpp"
#include "detail/xml_text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

namespace mocapseg {
namespace {

// Page layout, in px. The heat map is square and shares the time axis of the label rows.
constexpr double page_width = 900;
constexpr double margin_left = 100;  // room for the row names and the heat map's time labels
constexpr double margin_right = 24;
constexpr double plot_width = page_width - margin_left - margin_right;
constexpr double title_y = 22;
constexpr double subtitle_y = 40;
constexpr double subtitle_step = 14;  // between the subtitle's lines
constexpr double subtitle_chars = 120; // a line of 11 px sans-serif fits about this many within the plot
constexpr double row_height = 18;
constexpr double score_row_height = 40;
constexpr double row_gap = 6;
constexpr double legend_step = 74;
constexpr int heat_levels = 32;  // quantised colours, so that equal neighbours share one path

using detail::shortest;

std::string number(double value, int decimals) { return detail::fixed(value, decimals); }

std::string px(double value) { return number(value, 3); }

std::string hex_colour(double r, double g, double b) {
    const auto channel = [](double v) { return static_cast<int>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); };
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "#%02x%02x%02x", channel(r), channel(g), channel(b));
    return buffer;
}

// Viridis-like ramp for similarities in [0, 1]: dark blue (dissimilar) to yellow (alike).
std::string heat_colour(int level) {
    static constexpr std::array<std::array<double, 3>, 5> stops = {{{68, 1, 84}, {59, 82, 139}, {33, 145, 140},
                                                                    {94, 201, 98}, {253, 231, 37}}};
    const double t = (level + 0.5) / heat_levels * (stops.size() - 1);
    const auto low = std::min(static_cast<std::size_t>(t), stops.size() - 2);
    const double w = t - static_cast<double>(low);
    std::array<double, 3> c{};
    for (std::size_t i = 0; i < 3; ++i) c[i] = ((1 - w) * stops[low][i] + w * stops[low + 1][i]) / 255.0;
    return hex_colour(c[0], c[1], c[2]);
}

// Ten well-separated colours from `palette`, then hues spread by the golden angle at `lightness`.
std::string categorical_colour(int index, const char* const (&palette)[10], double lightness) {
    if (index >= 0 && index < 10) return palette[index];
    const double hue = std::fmod(std::abs(index) * 137.508, 360.0) / 60.0;
    const double s = 0.55, l = lightness;
    const double chroma = (1 - std::abs(2 * l - 1)) * s;
    const double x = chroma * (1 - std::abs(std::fmod(hue, 2.0) - 1));
    const double m = l - chroma / 2;
    const int sector = static_cast<int>(hue) % 6;
    const double r[] = {chroma, x, 0, 0, x, chroma}, g[] = {x, chroma, chroma, x, 0, 0}, b[] = {0, 0, x, chroma, chroma, x};
    return hex_colour(r[sector] + m, g[sector] + m, b[sector] + m);
}

// The paper method's k-means labels: light, Tableau's ten.
std::string label_colour(int label) {
    static const char* const light[10] = {"#4e79a7", "#f28e2b", "#e15759", "#76b7b2", "#59a14f",
                                          "#edc948", "#b07aa1", "#ff9da7", "#9c755f", "#bab0ac"};
    return categorical_colour(label, light, 0.55);
}

// Behaviours, of either method: darker, with white names, and never label N's colour for B N.
std::string behaviour_colour(int id) {
    static const char* const dark[10] = {"#1b7837", "#762a83", "#b35806", "#2166ac", "#8c510a",
                                         "#c51b7d", "#01665e", "#4d4d4d", "#7f3b08", "#542788"};
    return categorical_colour(id, dark, 0.35);
}

int heat_level(double similarity) {
    return std::clamp(static_cast<int>(std::floor(similarity * heat_levels)), 0, heat_levels - 1);
}

// A step of 1, 2 or 5 times a power of ten giving about ten ticks over `span`.
double tick_step(double span) {
    const double raw = span / 10.0;
    const double power = std::pow(10.0, std::floor(std::log10(raw)));
    for (const double factor : {1.0, 2.0, 5.0})
        if (factor * power >= raw) return factor * power;
    return 10.0 * power;
}

std::string metric(double value) { return std::isnan(value) ? "n/a" : number(value, 3); }

// Where things go on the shared time axis.
struct Timeline {
    double duration_s;
    long frames;
    int clip_length;
    double fps;
    double heat_top;   // the heat map's top edge, below the title and subtitle

    double x(double seconds) const { return margin_left + seconds / duration_s * plot_width; }
    // Start of clip `clip` (clip `clips` is the end of the recording).
    double clip_x(Eigen::Index clip) const {
        return x(static_cast<double>(std::min(static_cast<long>(clip) * clip_length, frames)) / fps);
    }
};

class Svg {
public:
    std::string text;

    void line(const std::string& cls, double x1, double y1, double x2, double y2, const std::string& extra = "") {
        text += "<line class=\"" + cls + "\" x1=\"" + px(x1) + "\" y1=\"" + px(y1) + "\" x2=\"" + px(x2) + "\" y2=\"" +
                px(y2) + "\"" + extra + "/>\n";
    }
    void rect(const std::string& cls, double x, double y, double w, double h, const std::string& title = "") {
        text += "<rect class=\"" + cls + "\" x=\"" + px(x) + "\" y=\"" + px(y) + "\" width=\"" + px(w) + "\" height=\"" +
                px(h) + "\"";
        text += title.empty() ? "/>\n" : "><title>" + xml::escape(title) + "</title></rect>\n";
    }
    void label(const std::string& cls, double x, double y, const std::string& content, const char* anchor = "start") {
        text += "<text class=\"" + cls + "\" x=\"" + px(x) + "\" y=\"" + px(y) + "\" text-anchor=\"" + anchor + "\">" +
                xml::escape(content) + "</text>\n";
    }
};

std::string style(int labels, int behaviours) {
    std::string css =
        "text{font-family:sans-serif;font-size:11px;fill:#222}\n"
        ".title{font-size:14px;font-weight:bold}\n"
        ".axis{stroke:#444;stroke-width:1;fill:none}\n"
        ".cut{stroke:#000;stroke-width:1;stroke-dasharray:4 2}\n"
        ".truth-interval{fill:#d62728;fill-opacity:0.35}\n"
        ".truth-cut{stroke:#d62728;stroke-width:1.5}\n"
        ".truth-segment{fill:#ddd}\n"
        ".truth-segment.odd{fill:#bbb}\n"
        ".cut-score{fill:#333}\n"
        ".score-floor{stroke:#d62728;stroke-width:1;stroke-dasharray:3 2}\n"
        ".removed-cut{fill:none;stroke:#888;stroke-width:1.5}\n"
        ".score-area{fill:#f4f4f4}\n";
    for (int level = 0; level < heat_levels; ++level) css += ".h" + std::to_string(level) + "{fill:" + heat_colour(level) + "}\n";
    for (int label = 0; label < labels; ++label) css += ".l" + std::to_string(label) + "{fill:" + label_colour(label) + "}\n";
    for (int id = 0; id < behaviours; ++id) css += ".b" + std::to_string(id) + "{fill:" + behaviour_colour(id) + "}\n";
    css += ".behaviour-name{font-size:10px;fill:#fff}\n";
    return css;
}

// One path per colour level; a run of equal-level cells in a row is one rectangle, in cell units.
void draw_heat_map(Svg& svg, const HeatMap& map, const Timeline& timeline) {
    const Eigen::Index cells = map.cells.rows();
    std::vector<std::string> paths(heat_levels);
    for (Eigen::Index row = 0; row < cells; ++row) {
        for (Eigen::Index column = 0; column < cells;) {
            const double value = map.cells(row, column);
            if (std::isnan(value)) {
                ++column;
                continue;
            }
            const int level = heat_level(value);
            Eigen::Index end = column + 1;
            while (end < cells && !std::isnan(map.cells(row, end)) && heat_level(map.cells(row, end)) == level) ++end;
            const std::string width = std::to_string(end - column);
            paths[static_cast<std::size_t>(level)] +=
                "M" + std::to_string(column) + " " + std::to_string(row) + "h" + width + "v1h-" + width + "z";
            column = end;
        }
    }
    // Cells are squares of clips_per_cell clips; the last one may reach past the recording's end,
    // which the clip path hides.
    const double cell_px = static_cast<double>(map.clips_per_cell * timeline.clip_length) / timeline.fps /
                           timeline.duration_s * plot_width;
    const double heat_top = timeline.heat_top;
    svg.text += "<defs><clipPath id=\"heat-area\"><rect x=\"" + px(margin_left) + "\" y=\"" + px(heat_top) + "\" width=\"" +
                px(plot_width) + "\" height=\"" + px(plot_width) + "\"/></clipPath></defs>\n";
    svg.text += "<g class=\"heat-map\" clip-path=\"url(#heat-area)\"><g transform=\"translate(" + px(margin_left) + " " +
                px(heat_top) + ") scale(" + number(cell_px, 6) + ")\" shape-rendering=\"crispEdges\">\n";
    for (int level = 0; level < heat_levels; ++level)
        if (!paths[static_cast<std::size_t>(level)].empty())
            svg.text += "<path class=\"h" + std::to_string(level) + "\" d=\"" + paths[static_cast<std::size_t>(level)] + "\"/>\n";
    svg.text += "</g></g>\n";
    svg.text += "<rect class=\"axis\" x=\"" + px(margin_left) + "\" y=\"" + px(heat_top) + "\" width=\"" + px(plot_width) +
                "\" height=\"" + px(plot_width) + "\"/>\n";
}

void draw_label_row(Svg& svg, const std::vector<int>& labels, const std::string& row, const std::string& name, double y,
                    const Timeline& timeline) {
    svg.label("row-name", margin_left - 8, y + row_height - 5, name, "end");
    for (const LabelRun& run : label_runs(labels)) {
        const double x0 = timeline.clip_x(run.first);
        const double x1 = timeline.clip_x(run.first + run.size);
        svg.rect("run " + row + " l" + std::to_string(run.label), x0, y, x1 - x0, row_height);
    }
}

// One bar per segment in its behaviour's colour, named where the name fits.
void draw_behaviour_row(Svg& svg, const Segmentation& r, double y, const Timeline& timeline) {
    svg.label("row-name", margin_left - 8, y + row_height - 5, "behaviours", "end");
    for (const Segment& s : r.segments) {
        const double x0 = timeline.x(s.start_s), x1 = timeline.x(s.end_s);
        const std::string name = segment_name(r, s);
        svg.rect("run behaviour b" + std::to_string(std::max(s.behaviour, 0)), x0, y, x1 - x0, row_height,
                 name + ": frames " + std::to_string(s.start_frame) + "-" + std::to_string(s.end_frame));
        if (x1 - x0 > 6.5 * static_cast<double>(name.size()) + 4)
            svg.label("behaviour-name", (x0 + x1) / 2, y + row_height - 5, name, "middle");
    }
}

// Kernel method: each cut kept as a bar as high as its score (0 at the bottom, 2 at the top), the
// floor as a line across, and each cut the floor removed as a hollow mark on the bottom edge.
void draw_score_row(Svg& svg, const Segmentation& r, const CutDecisions& cuts, double y, const Timeline& timeline) {
    svg.label("row-name", margin_left - 8, y + score_row_height / 2 + 4, "cut scores", "end");
    svg.rect("score-area", margin_left, y, plot_width, score_row_height);
    const auto height_of = [](double score) { return std::clamp(score, 0.0, 2.0) / 2.0 * score_row_height; };
    const double floor_y = y + score_row_height - height_of(cuts.floor);
    svg.line("score-floor", margin_left, floor_y, margin_left + plot_width, floor_y);
    svg.label("legend-name", margin_left + plot_width - 2, floor_y - 2, "floor " + shortest(cuts.floor), "end");
    for (const Cut& cut : r.cuts) {
        if (std::isnan(cut.score)) continue;   // placed by with_cut_count: the method gave it no score
        const double x = timeline.x(cut.time_s), h = height_of(cut.score);
        svg.rect("cut-score", x - 2, y + score_row_height - h, 4, h,
                 "cut at frame " + std::to_string(cut.frame) + ": score " + number(cut.score, 3));
    }
    for (const Eigen::Index clip : cuts.placed) {
        if (std::binary_search(cuts.kept.cuts.begin(), cuts.kept.cuts.end(), clip)) continue;
        const long frame = std::min(r.frames, static_cast<long>(clip) * timeline.clip_length) + 1;
        const double x = timeline.clip_x(clip);
        svg.text += "<rect class=\"removed-cut\" data-frame=\"" + std::to_string(frame) + "\" x=\"" + px(x - 3) +
                    "\" y=\"" + px(y + score_row_height - 7) + "\" width=\"6\" height=\"6\"><title>" +
                    xml::escape("cut at frame " + std::to_string(frame) + " removed: it scored below the floor " +
                                shortest(cuts.floor)) + "</title></rect>\n";
    }
}

void draw_truth_row(Svg& svg, const TrialTruth& truth, double y, const Timeline& timeline) {
    svg.label("row-name", margin_left - 8, y + row_height - 5, "truth", "end");
    // A truth boundary "after frame f" lies at f / fps, where a predicted cut at frame f + 1 lies.
    const auto at = [&](long frame) { return timeline.x(static_cast<double>(frame) / timeline.fps); };
    for (std::size_t i = 0; i < truth.segments.size(); ++i) {
        const TruthSegment& s = truth.segments[i];
        svg.rect(i % 2 == 0 ? "truth-segment" : "truth-segment odd", at(s.start_frame - 1), y,
                 at(s.end_frame) - at(s.start_frame - 1), row_height,
                 s.label + ": frames " + std::to_string(s.start_frame) + "-" + std::to_string(s.end_frame));
    }
    for (std::size_t i = 0; i < truth.cuts.size(); ++i) {
        const TruthCut& c = truth.cuts[i];
        const double x0 = at(c.first());
        svg.rect("truth-interval", x0, y, std::max(at(c.last()) - x0, 1.0), row_height,
                 "truth cut " + std::to_string(i + 1) + ": frames " + std::to_string(c.first()) + "-" +
                     std::to_string(c.last()) + ", most likely " + std::to_string(c.most_likely) +
                     (c.label_before.empty() ? "" : " (end of " + c.label_before + ")"));
        svg.line("truth-cut", at(c.most_likely), y, at(c.most_likely), y + row_height);
    }
}

void draw_time_axis(Svg& svg, const Timeline& timeline, double y, bool with_heat_map, const std::string& matrix) {
    const double heat_top = timeline.heat_top;
    svg.line("axis", margin_left, y, margin_left + plot_width, y);
    const double step = tick_step(timeline.duration_s);
    for (double t = 0; t <= timeline.duration_s + 1e-9 * step; t += step) {
        const double x = timeline.x(t);
        svg.line("axis", x, y, x, y + 5);
        svg.label("tick", x, y + 17, shortest(t), "middle");
        if (with_heat_map) {
            const double heat_y = heat_top + (x - margin_left);
            svg.line("axis", margin_left - 5, heat_y, margin_left, heat_y);
            svg.label("tick", margin_left - 8, heat_y + 4, shortest(t), "end");
        }
    }
    svg.label("axis-name", margin_left + plot_width / 2, y + 33, "time (s)", "middle");
    if (with_heat_map) {   // the heat map's rows are clips too, on the same scale, read downwards
        const double x = margin_left - 52, mid = heat_top + plot_width / 2;
        svg.text += "<text class=\"axis-name\" x=\"" + px(x) + "\" y=\"" + px(mid) + "\" text-anchor=\"middle\" transform=\"rotate(-90 " +
                    px(x) + " " + px(mid) + ")\">time (s), rows of the " + matrix + "</text>\n";
    }
}

// Returns the height used.
double draw_legend(Svg& svg, int labels, const Segmentation& r, double y, bool with_heat_map, const std::string& values) {
    double x = margin_left;
    double row_y = y;
    const auto entry = [&](const std::string& cls, const std::string& name, double step) {
        if (x + step > margin_left + plot_width) {
            x = margin_left;
            row_y += 18;
        }
        svg.rect("legend " + cls, x, row_y, 12, 12);
        svg.label("legend-name", x + 16, row_y + 10, name);
        x += step;
    };
    for (int label = 0; label < labels; ++label) entry("l" + std::to_string(label), "cluster " + std::to_string(label), legend_step);
    const std::vector<BehaviourTotal> behaviours = behaviour_totals(r);
    if (!behaviours.empty()) {
        x = margin_left;
        row_y += 18;
        for (const BehaviourTotal& b : behaviours) {
            const std::string name = behaviour_name(r, b.id);
            entry("b" + std::to_string(b.id), name, std::max(legend_step, 6.5 * static_cast<double>(name.size()) + 30));
        }
    }
    if (with_heat_map) {
        row_y += 24;
        svg.label("legend-name", margin_left, row_y + 10, values + " 0");
        const double swatch = 6;
        const double x0 = margin_left + 6.5 * static_cast<double>(values.size()) + 24;
        for (int level = 0; level < heat_levels; ++level)
            svg.rect("legend h" + std::to_string(level), x0 + level * swatch, row_y, swatch, 12);
        svg.label("legend-name", x0 + heat_levels * swatch + 6, row_y + 10, "1 (banded; blank outside the band)");
    }
    return row_y + 12 - y;
}

int label_count(const Trace& trace) {
    int labels = 0;
    for (const std::vector<int>& row : trace.label_rows)
        for (const int label : row) labels = std::max(labels, label + 1);
    return labels;
}

// The subtitle's settings, "k 15", "variance 0.9", ..., from the one list of options.
std::vector<std::string> parameter_texts(const std::vector<Parameter>& parameters) {
    std::vector<std::string> texts;
    for (const Parameter& p : parameters) {
        std::string& text = texts.emplace_back(p.key + " ");
        std::visit(
            [&text](auto value) {
                using T = decltype(value);
                if constexpr (std::is_same_v<T, std::string>) text += value;
                else if constexpr (std::is_floating_point_v<T>) text += shortest(value);
                else text += std::to_string(value);
            },
            p.value);
    }
    return texts;
}

// `parts` joined by `separator` into lines of at most subtitle_chars (a longer part alone on its line).
std::vector<std::string> wrapped(const std::vector<std::string>& parts, const std::string& separator) {
    std::vector<std::string> lines;
    for (const std::string& part : parts) {
        if (!lines.empty() && lines.back().size() + separator.size() + part.size() <= subtitle_chars)
            lines.back() += separator + part;
        else lines.push_back(part);
    }
    return lines;
}

}  // namespace

namespace {

// The heat map of a banded matrix of `clips` with `width` diagonals, entry (i, i + d) at(i, d).
template <class At>
HeatMap banded_heat_map(Eigen::Index clips, int width, const At& at, Eigen::Index max_cells) {
    if (max_cells < 1) throw Error("heat map: at least 1 cell per side is needed, got " + std::to_string(max_cells));
    HeatMap map;
    map.clips_per_cell = std::max<Eigen::Index>(1, (clips + max_cells - 1) / max_cells);
    const Eigen::Index per_cell = map.clips_per_cell;
    const Eigen::Index cells = (clips + per_cell - 1) / per_cell;
    Eigen::MatrixXd sum = Eigen::MatrixXd::Zero(cells, cells);
    Eigen::MatrixXd count = Eigen::MatrixXd::Zero(cells, cells);
    for (Eigen::Index i = 0; i < clips; ++i) {
        const Eigen::Index row = i / per_cell;
        sum(row, row) += 1.0;
        count(row, row) += 1.0;
        for (int d = 1; d <= width && i + d < clips; ++d) {
            const Eigen::Index column = (i + d) / per_cell;
            const double value = at(i, d);
            sum(row, column) += value;
            count(row, column) += 1.0;
            sum(column, row) += value;
            count(column, row) += 1.0;
        }
    }
    map.cells = (count.array() > 0).select(sum.array() / count.array(), std::numeric_limits<double>::quiet_NaN());
    return map;
}

}  // namespace

HeatMap similarity_heat_map(const SimilarityBand& band, Eigen::Index max_cells) {
    return banded_heat_map(band.clips, band.width, [&band](Eigen::Index i, int d) { return band.at(i, d); }, max_cells);
}

HeatMap kernel_heat_map(const KernelBand& kernel, Eigen::Index max_cells) {
    return banded_heat_map(kernel.clips, kernel.width, [&kernel](Eigen::Index i, int d) { return kernel.at(i, d); },
                           max_cells);
}

std::string to_svg(const Segmentation& r, const Trace& trace, const std::vector<Parameter>& parameters,
                   const std::string& input, const ReportOptions& report) {
    if (r.frames < 1 || !(r.fps > 0)) throw Error(input, "cannot draw a report: the result has no frames");
    if (trace.clip_length < 1) throw Error(input, "cannot draw a report: the trace has no clips (did it watch the run?)");
    // The paper's method shows its k-means labels, the kernel method its kernel and cuts.
    const bool paper = !trace.labels(LabelStage::clustered).empty();
    const bool with_heat_map = (paper ? trace.band.clips : trace.kernel.clips) > 0;
    const int labels = paper ? label_count(trace) : 0;

    // The page shows the file name (a long path would not fit); the document title has all of it.
    const std::string counts = std::to_string(r.frames) + " frames at " + shortest(r.fps) + " fps, " +
                               std::to_string(r.clips) + " clips, " + std::to_string(r.segments.size()) + " segments";
    std::string scores;
    if (report.truth) {
        TrialMetrics m;
        try {
            m = evaluate_trial(to_prediction(r), *report.truth, report.evaluation);
        } catch (const Error& e) {
            throw Error(input, "cannot score the report against the truth: " + e.message());
        }
        scores = " | A " + metric(m.accuracy) + ", F1 (" + shortest(report.evaluation.tolerance_s) + " s) " +
                 metric(m.tolerant.f1);
    }
    const std::string title = std::filesystem::path(input).filename().string() + " | " + counts + scores;
    const HeatMap map = !with_heat_map ? HeatMap{}
                        : paper        ? similarity_heat_map(trace.band, report.max_cells)
                                       : kernel_heat_map(trace.kernel, report.max_cells);
    const std::string values = paper ? "similarity" : "kernel";
    std::vector<std::string> subtitle = parameter_texts(parameters);
    if (with_heat_map)
        subtitle.push_back("heat map: mean " + values + " of " + std::to_string(map.clips_per_cell) + "x" +
                           std::to_string(map.clips_per_cell) + " clips per cell");
    const std::vector<std::string> subtitle_lines = wrapped(subtitle, ", ");

    Svg body;
    body.label("title", margin_left, title_y, title);
    for (std::size_t i = 0; i < subtitle_lines.size(); ++i)
        body.label("subtitle", margin_left, subtitle_y + subtitle_step * static_cast<double>(i), subtitle_lines[i]);
    const double heat_top = subtitle_y + subtitle_step * static_cast<double>(subtitle_lines.size() - 1) + 20;
    const Timeline timeline{static_cast<double>(r.frames) / r.fps, r.frames, trace.clip_length, r.fps, heat_top};
    if (with_heat_map) draw_heat_map(body, map, timeline);

    double y = (with_heat_map ? heat_top + plot_width : heat_top) + 14;
    const double row_pitch = row_height + row_gap;
    if (paper) {
        draw_label_row(body, trace.labels(LabelStage::clustered), "clustered", "k-means", y, timeline);
        draw_label_row(body, trace.labels(LabelStage::median), "median", "median filter", y + row_pitch, timeline);
        draw_label_row(body, trace.labels(LabelStage::final), "final", "mode + merge", y + 2 * row_pitch, timeline);
        y += 3 * row_pitch;
    } else {
        draw_score_row(body, r, trace.cuts, y, timeline);
        y += score_row_height + row_gap;
    }
    draw_behaviour_row(body, r, y, timeline);
    const double cuts_bottom = y + row_height;
    double rows_bottom = cuts_bottom;
    if (report.truth) {
        draw_truth_row(body, *report.truth, y + row_pitch, timeline);
        rows_bottom += row_pitch;
    }
    for (const Cut& cut : r.cuts) {
        const double x = timeline.x(cut.time_s);
        body.line("cut", x, heat_top, x, cuts_bottom, " data-frame=\"" + std::to_string(cut.frame) + "\"");
    }
    const double axis_y = rows_bottom + 8;
    draw_time_axis(body, timeline, axis_y, with_heat_map, paper ? "similarity matrix" : "clip kernel");
    const double legend_y = axis_y + 48;
    const double height = legend_y + draw_legend(body, labels, r, legend_y, with_heat_map, values) + 16;

    std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
    svg += "<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" width=\"" + number(page_width, 0) + "\" height=\"" +
           number(height, 0) + "\" viewBox=\"0 0 " + number(page_width, 0) + " " + number(height, 0) + "\">\n";
    svg += "<title>" + xml::escape(input + " | " + counts + scores) + "</title>\n";
    const std::vector<BehaviourTotal> behaviours = behaviour_totals(r);
    svg += "<style>\n" + style(labels, behaviours.empty() ? 0 : behaviours.back().id + 1) + "</style>\n";
    svg += "<rect x=\"0\" y=\"0\" width=\"100%\" height=\"100%\" fill=\"#fff\"/>\n";
    svg += body.text;
    svg += "</svg>\n";
    return svg;
}

}  // namespace mocapseg
