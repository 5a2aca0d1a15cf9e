// SPDX-License-Identifier: MIT
// The SVG report: heat-map pooling by hand, well-formed and self-contained SVG, one bar per label
// run in each row at the right place, every cut marked, truth drawn and scored, text escaped, and
// a one-hour recording kept small. Also `mocapseg-cli --report`.
#include "cli_run.hpp"
#include "test_support.hpp"
#include "xml_reader.hpp"
#include "../fuzz/invariants.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/stages/label_runs.hpp>
#include <mocapseg/outputs/report.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace {

using xml_reader::Document;
using xml_reader::Element;

using test_support::make_band;

std::vector<int> from_runs(const std::vector<std::pair<int, int>>& runs) {  // (label, length)
    std::vector<int> labels;
    for (const auto& [label, length] : runs) labels.insert(labels.end(), static_cast<std::size_t>(length), label);
    return labels;
}

// A result as the segmenter would make it from `final_labels`, with clip_length frames per clip.
invariants::Traced make_result(long frames, double fps, int clip_length, std::vector<int> clustered,
                             std::vector<int> median, std::vector<int> final_labels) {
    invariants::Traced r;
    r.frames = frames;
    r.fps = fps;
    r.clips = static_cast<Eigen::Index>(final_labels.size());
    for (const mocapseg::LabelRun& run : mocapseg::label_runs(final_labels)) {
        mocapseg::Segment s;
        s.start_frame = static_cast<long>(run.first) * clip_length + 1;
        s.end_frame = std::min(frames, static_cast<long>(run.first + run.size) * clip_length);
        s.start_s = static_cast<double>(s.start_frame - 1) / fps;
        s.end_s = static_cast<double>(s.end_frame) / fps;
        s.cluster = run.label;
        if (!r.segments.empty()) r.cuts.push_back({s.start_frame, s.start_s});
        r.segments.push_back(s);
    }
    r.labels_clustered = std::move(clustered);
    r.labels_median = std::move(median);
    r.labels_mode = final_labels;
    r.labels_final = std::move(final_labels);
    return r;
}

// 100 frames at 10 fps in 10 clips of 10 frames: a 10 s recording.
invariants::Traced small_result() {
    invariants::Traced r = make_result(100, 10.0, 10, from_runs({{0, 2}, {1, 1}, {0, 1}, {1, 2}, {2, 4}}),
                                     from_runs({{0, 3}, {1, 3}, {2, 4}}), from_runs({{0, 4}, {1, 6}}));
    r.band = make_band(10, 3, [](Eigen::Index i, int d) { return 0.1 * static_cast<double>((i + d) % 10); });
    return r;
}

// The report of `r` as the CLI draws it: the segmentation, the trace of its run, the parameters.
std::string to_svg(const invariants::Traced& r, const mocapseg::Options& o, const std::string& input,
                   const mocapseg::ReportOptions& report = {}) {
    mocapseg::Segmentation s{r.frames, r.fps, r.clips, r.cuts, r.segments, {}, {}};
    mocapseg::Trace trace;
    trace.on_band(r.band, o.clips.length);
    trace.on_labels(mocapseg::LabelStage::clustered, r.labels_clustered);
    trace.on_labels(mocapseg::LabelStage::median, r.labels_median);
    trace.on_labels(mocapseg::LabelStage::mode, r.labels_mode);
    trace.on_labels(mocapseg::LabelStage::final, r.labels_final);
    return mocapseg::to_svg(s, trace, mocapseg::parameters(o), input, report);
}

mocapseg::Options small_options() {
    mocapseg::Options o;
    o.method = mocapseg::Method::paper;
    o.clips.length = 10;
    o.kmeans.clusters = 3;
    return o;
}

double number_attribute(const Element& e, const std::string& key) { return std::stod(e.attribute(key)); }

std::string label_class(const Element& e) {
    for (int label = 0; label < 100; ++label)
        if (e.has_class("l" + std::to_string(label))) return "l" + std::to_string(label);
    return "";
}

// The bars of one row, checked against the label runs: one rect each, in order, adjacent, each as
// wide as its run's share of the recording, coloured by its label. Returns the row's x extent.
std::pair<double, double> check_row(const Document& svg, const std::string& row, const std::vector<int>& labels,
                                    long frames, int clip_length) {
    const std::vector<mocapseg::LabelRun> runs = mocapseg::label_runs(labels);
    const std::vector<const Element*> bars = svg.with_classes("rect", {"run", row});
    REQUIRE(bars.size() == runs.size());
    const double left = number_attribute(*bars.front(), "x");
    const double right = number_attribute(*bars.back(), "x") + number_attribute(*bars.back(), "width");
    const double px_per_frame = (right - left) / static_cast<double>(frames);
    for (std::size_t i = 0; i < runs.size(); ++i) {
        const long first_frame = static_cast<long>(runs[i].first) * clip_length;
        const long end_frame = std::min(frames, static_cast<long>(runs[i].first + runs[i].size) * clip_length);
        CHECK(number_attribute(*bars[i], "x") == Approx(left + px_per_frame * static_cast<double>(first_frame)).margin(0.002));
        CHECK(number_attribute(*bars[i], "width") ==
              Approx(px_per_frame * static_cast<double>(end_frame - first_frame)).margin(0.002));
        CHECK(label_class(*bars[i]) == "l" + std::to_string(runs[i].label));
    }
    return {left, right};
}

// The kernel method's view of a 10 s recording of 10 clips of 10 frames: its kernel (0.5 everywhere
// in a band of 3), cuts placed at clips 3, 5 and 8, of which the floor 0.3 kept 3 (score 0.9) and 8 (0.4).
struct KernelRun {
    mocapseg::Segmentation segmentation;
    mocapseg::Trace trace;
};

KernelRun kernel_run() {
    KernelRun run;
    invariants::Traced r = make_result(100, 10.0, 10, {}, {}, from_runs({{0, 3}, {1, 5}, {2, 2}}));
    REQUIRE(r.cuts.size() == 2);
    r.cuts[0].score = 0.9;
    r.cuts[1].score = 0.4;
    run.segmentation = mocapseg::Segmentation{r.frames, r.fps, r.clips, r.cuts, r.segments, {}, {}};
    mocapseg::KernelBand kernel;
    kernel.width = 3;
    kernel.clips = 10;
    for (int i = 0; i < 10; ++i)
        for (int d = 1; d <= 3; ++d) kernel.prefix.push_back(0.5f * static_cast<float>(d));
    run.trace.on_kernel(kernel, 10);
    mocapseg::CutDecisions cuts;
    cuts.placed = {3, 5, 8};
    cuts.kept.cuts = {3, 8};
    cuts.kept.scores = {0.9, 0.4};
    cuts.floor = 0.3;
    run.trace.on_cuts(cuts);
    run.trace.on_labels(mocapseg::LabelStage::final, r.labels_final);
    return run;
}

std::string row_names(const Document& svg) {
    std::string names;
    for (const Element* t : svg.named("text"))
        if (t->has_class("row-name")) names += t->text + "|";
    return names;
}

// The fill the report's style gives `.cls`.
std::string fill_of(const std::string& text, const std::string& cls) {
    const std::size_t at = text.find("\n." + cls + "{fill:");
    REQUIRE(at != std::string::npos);
    const std::size_t from = at + cls.size() + 8;
    return text.substr(from, text.find('}', from) - from);
}

std::string document_title(const Document& svg) {
    const Element& title = svg.elements[svg.root().children.at(0)];
    REQUIRE(title.name == "title");
    return title.text;
}

std::string visible_title(const Document& svg) {
    for (const Element* text : svg.named("text"))
        if (text->has_class("title")) return text->text;
    FAIL("no visible title");
    return "";
}

}  // namespace

TEST_CASE("heat map without pooling is the banded matrix") {
    const auto band = make_band(5, 2, [](Eigen::Index i, int d) { return 0.1 * static_cast<double>(i) + 0.01 * d; });
    const mocapseg::HeatMap map = mocapseg::similarity_heat_map(band, 5);
    REQUIRE(map.clips_per_cell == 1);
    REQUIRE(map.cells.rows() == 5);
    REQUIRE(map.cells.cols() == 5);
    for (Eigen::Index i = 0; i < 5; ++i) CHECK(map.cells(i, i) == 1.0);
    CHECK(map.cells(0, 1) == Approx(0.01));
    CHECK(map.cells(1, 0) == Approx(0.01));
    CHECK(map.cells(0, 2) == Approx(0.02));
    CHECK(map.cells(2, 4) == Approx(0.22));
    CHECK(map.cells(4, 2) == Approx(0.22));
    CHECK(std::isnan(map.cells(0, 3)));   // |i - j| = 3 > width: outside the band
    CHECK(std::isnan(map.cells(4, 0)));
}

TEST_CASE("heat map pooling takes the mean of the in-band entries of each cell") {
    // 5 clips, 3 clips per cell: cells cover clips {0,1,2} and {3,4}.
    const auto band = make_band(5, 2, [](Eigen::Index i, int d) { return 0.1 * static_cast<double>(i) + 0.01 * d; });
    const mocapseg::HeatMap map = mocapseg::similarity_heat_map(band, 2);
    REQUIRE(map.clips_per_cell == 3);
    REQUIRE(map.cells.rows() == 2);
    // (0,0): 3 diagonal ones and the pairs (0,1) 0.01, (1,2) 0.11, (0,2) 0.02, each twice.
    CHECK(map.cells(0, 0) == Approx((3.0 + 2 * (0.01 + 0.11 + 0.02)) / 9.0));
    // (0,1): only (1,3) 0.12, (2,3) 0.21, (2,4) 0.22 lie in the band.
    CHECK(map.cells(0, 1) == Approx((0.12 + 0.21 + 0.22) / 3.0));
    CHECK(map.cells(1, 0) == Approx(map.cells(0, 1)));
    // (1,1): 2 diagonal ones and (3,4) 0.31 twice.
    CHECK(map.cells(1, 1) == Approx((2.0 + 2 * 0.31) / 4.0));
    CHECK_THROWS_WITH(mocapseg::similarity_heat_map(band, 0), Catch::Contains("at least 1 cell"));
}

TEST_CASE("report is well-formed, self-contained SVG with one bar per label run") {
    const invariants::Traced r = small_result();
    const std::string text = to_svg(r, small_options(), "take.amc");
    const Document svg = xml_reader::parse(text);
    REQUIRE(svg.root().name == "svg");
    CHECK(svg.root().attribute("xmlns") == "http://www.w3.org/2000/svg");

    // Nothing outside the file: no links, no imported styles or fonts, only generic font families.
    CHECK(text.find("href") == std::string::npos);
    CHECK(text.find("@import") == std::string::npos);
    CHECK(text.find("@font-face") == std::string::npos);
    for (std::size_t at = text.find("url("); at != std::string::npos; at = text.find("url(", at + 1))
        CHECK(text.compare(at, 5, "url(#") == 0);
    CHECK(text.find("font-family:sans-serif") != std::string::npos);

    const auto clustered = check_row(svg, "clustered", r.labels_clustered, r.frames, 10);
    const auto median = check_row(svg, "median", r.labels_median, r.frames, 10);
    const auto final_row = check_row(svg, "final", r.labels_final, r.frames, 10);
    CHECK(clustered == median);   // the rows share one time axis
    CHECK(median == final_row);

    // The heat map: one path per colour level, squares of one clip, no links.
    const std::vector<const Element*> heat = svg.with_classes("g", {"heat-map"});
    REQUIRE(heat.size() == 1);
    CHECK_FALSE(svg.named("path").empty());
    CHECK(svg.named("path").size() <= 32);

    // A legend entry per k-means cluster 0..m-1.
    std::vector<std::string> legend;
    for (const Element* t : svg.named("text"))
        if (t->has_class("legend-name") && t->text.rfind("cluster ", 0) == 0) legend.push_back(t->text);
    CHECK(legend == std::vector<std::string>{"cluster 0", "cluster 1", "cluster 2"});

    CHECK(svg.with_classes("rect", {"truth-interval"}).empty());
    CHECK(visible_title(svg).find("A ") == std::string::npos);

    // Both axes have a title: time across (shared with the label rows), time down the heat map's rows.
    std::vector<const Element*> axis_names;
    for (const Element* t : svg.named("text"))
        if (t->has_class("axis-name")) axis_names.push_back(t);
    REQUIRE(axis_names.size() == 2);
    CHECK(axis_names[0]->text == "time (s)");
    CHECK(axis_names[0]->attributes.count("transform") == 0);
    CHECK(axis_names[1]->text == "time (s), rows of the similarity matrix");
    CHECK(axis_names[1]->attribute("transform").rfind("rotate(-90 ", 0) == 0);
}

TEST_CASE("report draws the behaviours: one bar per segment in its behaviour's colour, named") {
    invariants::Traced r = make_result(100, 10.0, 10, from_runs({{0, 10}}), from_runs({{0, 10}}),
                                       from_runs({{0, 3}, {1, 4}, {2, 3}}));
    r.band = make_band(10, 3, [](Eigen::Index, int) { return 0.5; });
    REQUIRE(r.segments.size() == 3);
    const int behaviours[3] = {0, 1, 0};
    for (std::size_t i = 0; i < 3; ++i) r.segments[i].behaviour = behaviours[i];
    mocapseg::Segmentation s{r.frames, r.fps, r.clips, r.cuts, r.segments, {}, {}};
    s.behaviour_names = {"walk"};
    mocapseg::Trace trace;
    trace.on_band(r.band, 10);
    for (const auto stage : {mocapseg::LabelStage::clustered, mocapseg::LabelStage::median, mocapseg::LabelStage::mode,
                             mocapseg::LabelStage::final})
        trace.on_labels(stage, r.labels_final);
    const Document svg = xml_reader::parse(mocapseg::to_svg(s, trace, mocapseg::parameters(small_options()), "take.amc", {}));

    const std::vector<const Element*> bars = svg.with_classes("rect", {"run", "behaviour"});
    const std::vector<const Element*> finals = svg.with_classes("rect", {"run", "final"});
    REQUIRE(bars.size() == 3);
    REQUIRE(finals.size() == 3);
    const char* const classes[3] = {"b0", "b1", "b0"};
    const char* const titles[3] = {"walk: frames 1-30", "B1: frames 31-70", "walk: frames 71-100"};
    for (std::size_t i = 0; i < 3; ++i) {
        CHECK(bars[i]->has_class(classes[i]));
        CHECK(number_attribute(*bars[i], "x") == Approx(number_attribute(*finals[i], "x")));   // same time axis
        CHECK(number_attribute(*bars[i], "width") == Approx(number_attribute(*finals[i], "width")));
        REQUIRE(bars[i]->children.size() == 1);
        CHECK(svg.elements[bars[i]->children[0]].text == titles[i]);
    }
    std::vector<std::string> names, legend;
    for (const Element* t : svg.named("text")) {
        if (t->has_class("behaviour-name")) names.push_back(t->text);
        if (t->has_class("legend-name")) legend.push_back(t->text);
    }
    CHECK(names == std::vector<std::string>{"walk", "B1", "walk"});
    CHECK(std::count(legend.begin(), legend.end(), "walk") == 1);
    CHECK(std::count(legend.begin(), legend.end(), "B1") == 1);
}

TEST_CASE("report marks every cut where its segment starts") {
    invariants::Traced r = make_result(100, 10.0, 10, from_runs({{0, 10}}), from_runs({{0, 10}}),
                                     from_runs({{0, 3}, {1, 2}, {2, 4}, {0, 1}}));
    r.band = make_band(10, 3, [](Eigen::Index, int) { return 0.5; });
    REQUIRE(r.cuts.size() == 3);
    const Document svg = xml_reader::parse(to_svg(r, small_options(), "take.amc"));
    const std::vector<const Element*> cuts = svg.with_classes("line", {"cut"});
    const std::vector<const Element*> final_bars = svg.with_classes("rect", {"run", "final"});
    REQUIRE(cuts.size() == r.cuts.size());
    REQUIRE(final_bars.size() == r.segments.size());
    for (std::size_t i = 0; i < cuts.size(); ++i) {
        CHECK(cuts[i]->attribute("data-frame") == std::to_string(r.cuts[i].frame));
        CHECK(number_attribute(*cuts[i], "x1") == Approx(number_attribute(*final_bars[i + 1], "x")).margin(0.002));
        CHECK(number_attribute(*cuts[i], "x2") == number_attribute(*cuts[i], "x1"));
    }
}

TEST_CASE("report with truth draws intervals and most likely cuts and scores A and F1") {
    invariants::Traced r = small_result();   // one cut, at frame 41 (boundary 40)
    mocapseg::ReportOptions report;
    mocapseg::TrialTruth truth;
    truth.has_cuts = true;
    truth.frames = 100;
    truth.cuts = {{35, 40, 45, "walk & <run>"}};
    report.truth = truth;
    const Document svg = xml_reader::parse(to_svg(r, small_options(), "take.amc", report));
    const std::vector<const Element*> intervals = svg.with_classes("rect", {"truth-interval"});
    REQUIRE(intervals.size() == 1);
    REQUIRE(svg.with_classes("line", {"truth-cut"}).size() == 1);
    // The interval spans frames 35..45 of the 100, on the bars' axis.
    const std::vector<const Element*> bars = svg.with_classes("rect", {"run", "final"});
    const double left = number_attribute(*bars.front(), "x");
    const double px_per_frame = (number_attribute(*bars.back(), "x") + number_attribute(*bars.back(), "width") - left) / 100.0;
    CHECK(number_attribute(*intervals[0], "x") == Approx(left + 35 * px_per_frame).margin(0.002));
    CHECK(number_attribute(*intervals[0], "width") == Approx(10 * px_per_frame).margin(0.002));
    const Element& tooltip = svg.elements.at(intervals[0]->children.at(0));
    CHECK(tooltip.text.find("walk & <run>") != std::string::npos);   // escaped in the file, intact when read
    // The predicted boundary 40 lies inside [35, 45]: nothing false, nothing missed, one hit.
    CHECK(visible_title(svg).find("A 1.000, F1 (0.5 s) 1.000") != std::string::npos);

    // Boundary 40 is 30 frames before [70, 80], its nearest interval: a = 0.3, e = 0 (not missed),
    // and no hit within 0.5 s (5 frames).
    report.truth->cuts = {{70, 75, 80, "walk"}};
    const Document far = xml_reader::parse(to_svg(r, small_options(), "take.amc", report));
    CHECK(visible_title(far).find("A 0.700, F1 (0.5 s) 0.000") != std::string::npos);
}

TEST_CASE("report refuses truth of another length, naming the input") {
    mocapseg::ReportOptions report;
    mocapseg::TrialTruth truth;
    truth.has_cuts = true;
    truth.frames = 99;
    report.truth = truth;
    CHECK_THROWS_WITH(to_svg(small_result(), small_options(), "take.amc", report),
                      Catch::Contains("take.amc: cannot score the report") && Catch::Contains("99"));
}

TEST_CASE("report escapes the file name") {
    const std::string name = "runs/a&b <1>.amc";
    const std::string text = to_svg(small_result(), small_options(), name);
    CHECK(text.find("a&b") == std::string::npos);
    const Document svg = xml_reader::parse(text);
    CHECK(document_title(svg).rfind(name + " | ", 0) == 0);
    CHECK(visible_title(svg).rfind("a&b <1>.amc | ", 0) == 0);
}

TEST_CASE("report of a file name that is not UTF-8 is still well-formed XML") {
    const std::string name = "runs/\xc4" "bung\xff\xef\xbf\xbe.amc";   // Latin-1, a stray byte, U+FFFE
    const std::string text = to_svg(small_result(), small_options(), name);
    const Document svg = xml_reader::parse(text);
    CHECK(document_title(svg).rfind("runs/\xef\xbf\xbd" "bung\xef\xbf\xbd\xef\xbf\xbd.amc | ", 0) == 0);
}

TEST_CASE("report of a one-hour recording stays small") {
    // 432,000 frames at 120 fps in 28,800 clips of 15, with realistic run lengths per row.
    const long frames = 432000;
    const Eigen::Index clips = 28800;
    std::uint64_t state = 12345;
    const auto next = [&state](int low, int high) {   // a small LCG: deterministic, no <random> distributions
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return low + static_cast<int>((state >> 33) % static_cast<std::uint64_t>(high - low + 1));
    };
    const auto runs_of = [&](int low, int high) {
        std::vector<int> labels;
        int label = 0;
        while (static_cast<Eigen::Index>(labels.size()) < clips) {
            labels.insert(labels.end(), static_cast<std::size_t>(next(low, high)), label);
            label = (label + next(1, 9)) % 10;
        }
        labels.resize(static_cast<std::size_t>(clips));
        return labels;
    };
    invariants::Traced r = make_result(frames, 120.0, 15, runs_of(1, 30), runs_of(10, 60), runs_of(100, 600));
    r.band = make_band(clips, 150, [](Eigen::Index i, int d) { return 0.5 + 0.5 * std::sin(0.37 * static_cast<double>(i) + d); });
    mocapseg::Options o;
    const std::string text = to_svg(r, o, "hour.amc");
    CHECK(text.size() < 2'000'000);
    const Document svg = xml_reader::parse(text);
    check_row(svg, "clustered", r.labels_clustered, frames, 15);
    check_row(svg, "median", r.labels_median, frames, 15);
    check_row(svg, "final", r.labels_final, frames, 15);
    CHECK(svg.with_classes("line", {"cut"}).size() == r.cuts.size());
    const mocapseg::HeatMap map = mocapseg::similarity_heat_map(r.band, mocapseg::ReportOptions{}.max_cells);
    CHECK(map.cells.rows() <= 400);
    CHECK(mocapseg::similarity_heat_map(r.band, 400).cells.rows() == 400);   // 72 clips per cell
}

TEST_CASE("a kernel run's report shows the kernel, each cut's score against the floor and the cuts it removed") {
    KernelRun run = kernel_run();
    const std::string text =
        mocapseg::to_svg(run.segmentation, run.trace, mocapseg::parameters(mocapseg::Options{}), "take.amc");
    const Document svg = xml_reader::parse(text);
    // Its own rows, none of the paper method's.
    CHECK(row_names(svg) == "cut scores|behaviours|");
    CHECK(svg.with_classes("rect", {"run", "clustered"}).empty());
    CHECK(svg.with_classes("rect", {"run", "final"}).empty());
    CHECK(text.find("k-means") == std::string::npos);
    // The heat map is the kernel's: 0.5 off the diagonal, so one colour level besides the diagonal's.
    CHECK(svg.named("path").size() == 2);
    CHECK(text.find("heat map: mean kernel of 1x1 clips per cell") != std::string::npos);

    // One bar per cut, as high as its score on the row's 0..2 scale, at the cut; the floor across.
    const std::vector<const Element*> bars = svg.with_classes("rect", {"cut-score"});
    const std::vector<const Element*> cuts = svg.with_classes("line", {"cut"});
    REQUIRE(bars.size() == 2);
    REQUIRE(cuts.size() == 2);
    const std::vector<const Element*> floor = svg.with_classes("line", {"score-floor"});
    REQUIRE(floor.size() == 1);
    const double bottom = number_attribute(*bars[0], "y") + number_attribute(*bars[0], "height");
    const double full = number_attribute(*bars[0], "height") / 0.45;   // 0.9 of 2
    CHECK(number_attribute(*bars[1], "height") == Approx(full * 0.2).margin(0.002));
    CHECK(number_attribute(*floor[0], "y1") == Approx(bottom - full * 0.15).margin(0.002));
    for (std::size_t i = 0; i < 2; ++i)
        CHECK(number_attribute(*bars[i], "x") + 2 == Approx(number_attribute(*cuts[i], "x1")).margin(0.002));
    CHECK(svg.elements[bars[0]->children.at(0)].text == "cut at frame 31: score 0.900");

    // The cut the floor removed (clip 5: frame 51), marked where it was placed.
    const std::vector<const Element*> removed = svg.with_classes("rect", {"removed-cut"});
    REQUIRE(removed.size() == 1);
    CHECK(removed[0]->attribute("data-frame") == "51");
    const double x31 = number_attribute(*cuts[0], "x1"), x81 = number_attribute(*cuts[1], "x1");
    CHECK(number_attribute(*removed[0], "x") + 3 == Approx(x31 + (x81 - x31) * 0.4).margin(0.002));
}

TEST_CASE("report subtitle wraps to the page, and behaviours are not coloured like labels") {
    // The kernel method's parameters are far longer than one line of the page.
    KernelRun run = kernel_run();
    const std::string text =
        mocapseg::to_svg(run.segmentation, run.trace, mocapseg::parameters(mocapseg::Options{}), "take.amc");
    const Document svg = xml_reader::parse(text);
    std::vector<const Element*> lines;
    for (const Element* t : svg.named("text"))
        if (t->has_class("subtitle")) lines.push_back(t);
    REQUIRE(lines.size() >= 2);
    std::string joined;
    for (const Element* line : lines) {
        CHECK(line->text.size() <= 120);   // about 780 px of 11 px sans-serif: inside the plot's width
        joined += (joined.empty() ? "" : ", ") + line->text;
    }
    CHECK(joined.rfind("method kernel, clip_duration_s 0.125", 0) == 0);
    CHECK(joined.find("score_floor 0.3") != std::string::npos);
    for (std::size_t i = 1; i < lines.size(); ++i)
        CHECK(number_attribute(*lines[i], "y") > number_attribute(*lines[i - 1], "y"));
    // The heat map starts below the last line.
    const std::vector<const Element*> frame = svg.with_classes("rect", {"axis"});
    REQUIRE_FALSE(frame.empty());
    CHECK(number_attribute(*frame[0], "y") > number_attribute(*lines.back(), "y"));

    // A paper run with three labels and three behaviours: label N and BN in different colours.
    invariants::Traced r = small_result();
    for (std::size_t i = 0; i < r.segments.size(); ++i) r.segments[i].behaviour = static_cast<int>(i);
    const std::string paper = to_svg(r, small_options(), "take.amc");
    for (int i = 0; i < 2; ++i) {
        INFO(i);
        CHECK(fill_of(paper, "l" + std::to_string(i)) != fill_of(paper, "b" + std::to_string(i)));
        for (int j = 0; j < 3; ++j) CHECK(fill_of(paper, "l" + std::to_string(j)) != fill_of(paper, "b" + std::to_string(i)));
    }
}

TEST_CASE("mocapseg-cli --report writes the SVG beside the usual output") {
    const auto dir = cli_run::scratch("report");
    const std::string svg_path = (dir / "sample.svg").string();
    const std::string sample = cli_run::quoted(test_support::sample_data("sample.amc"));
    const std::string truth = cli_run::quoted(test_support::sample_data("sample_truth.tsv"));
    const cli_run::Run run = cli_run::cli("--report " + cli_run::quoted(svg_path) + " --truth " + truth + " " + sample);
    REQUIRE(run.status == 0);
    const auto result = nlohmann::json::parse(run.out);
    const Document svg = xml_reader::parse(test_support::read_text(svg_path));
    CHECK(svg.with_classes("rect", {"run", "behaviour"}).size() == result.at("segments").size());
    CHECK(svg.with_classes("line", {"cut"}).size() == result.at("cuts").size());
    CHECK(svg.with_classes("rect", {"cut-score"}).size() == result.at("cuts").size());   // the default, kernel method
    CHECK(svg.with_classes("rect", {"truth-interval"}).size() == 5);   // sample_truth.tsv has 5 cuts
    CHECK(visible_title(svg).find("F1 (0.5 s)") != std::string::npos);
}

TEST_CASE("mocapseg-cli --report usage errors") {
    const auto dir = cli_run::scratch("report-usage");
    const std::string svg_path = cli_run::quoted((dir / "r.svg").string());
    const std::string sample = cli_run::quoted(test_support::sample_data("sample.amc"));
    const cli_run::Run two = cli_run::cli("--report " + svg_path + " " + sample + " " + sample);
    CHECK(two.status == 2);
    CHECK(two.err.find("--report draws one recording, got 2 input files") != std::string::npos);
    const cli_run::Run truth_alone = cli_run::cli("--truth " + cli_run::quoted(test_support::sample_data("sample_truth.tsv")) + " " + sample);
    CHECK(truth_alone.status == 2);
    // A truth file without this trial: an input error naming the truth file; no report written.
    const cli_run::Run other = cli_run::cli("--report " + svg_path + " --truth " +
                                            cli_run::quoted(test_support::test_data("truth_cuts.tsv")) + " " + sample);
    CHECK(other.status == 1);
    CHECK(other.err.find("truth_cuts.tsv: has no truth for trial 'sample'") != std::string::npos);
    CHECK_FALSE(std::filesystem::exists(dir / "r.svg"));
}
