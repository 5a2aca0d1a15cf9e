// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/eval/metrics.hpp"
#include "mocapseg/eval/truth.hpp"

#include "test_support.hpp"
#include "eval/assignment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <random>
#include <sstream>
#include <type_traits>

using Catch::Matchers::Contains;
using mocapseg::CountMatrix;
using mocapseg::Prediction;
using mocapseg::Segment;
using mocapseg::TrialMetrics;
using mocapseg::TrialTruth;
using mocapseg::TruthCut;
using mocapseg::TruthSegment;
using test_support::cmu_data;
using test_support::test_data;

namespace {

// Truth cuts as the files give them: numbers are the last frame of the segment a cut ends.
TrialTruth truth_with_cuts(const std::vector<TruthCut>& cuts, long frames) {
    TrialTruth truth;
    truth.has_cuts = true;
    truth.cuts = cuts;
    truth.frames = frames;
    return truth;
}

// Predicted cuts are first frames of new segments, so cut c is compared as boundary c - 1.
Prediction prediction_with_cuts(const std::vector<long>& cuts, long frames, double fps = 120.0) {
    Prediction prediction;
    prediction.frames = frames;
    prediction.fps = fps;
    prediction.cuts.assign(cuts.begin(), cuts.end());
    return prediction;
}

// Two truth cuts in N = 1000 frames: intervals [100, 200] (most likely 150) and [500, 600] (550).
TrialTruth two_cuts() { return truth_with_cuts({{100, 150, 200, "walk"}, {500, 550, 600, "run"}}, 1000); }

long cost_of(const CountMatrix& cost, const std::vector<Eigen::Index>& assignment) {
    long total = 0;
    for (std::size_t i = 0; i < assignment.size(); ++i)
        if (assignment[i] >= 0) total += cost(static_cast<Eigen::Index>(i), assignment[i]);
    return total;
}

// Smallest cost over every injective map of the rows (rows <= cols) to the columns.
long brute_force_min_cost(const CountMatrix& cost) {
    std::vector<Eigen::Index> columns(static_cast<std::size_t>(cost.cols()));
    std::iota(columns.begin(), columns.end(), 0);
    long best = std::numeric_limits<long>::max();
    do {
        long total = 0;
        for (Eigen::Index i = 0; i < cost.rows(); ++i) total += cost(i, columns[static_cast<std::size_t>(i)]);
        best = std::min(best, total);
    } while (std::next_permutation(columns.begin(), columns.end()));
    return best;
}

bool is_one_to_one(const std::vector<Eigen::Index>& assignment, Eigen::Index cols) {
    std::vector<bool> used(static_cast<std::size_t>(cols), false);
    for (const Eigen::Index j : assignment) {
        if (j < 0) continue;
        if (j >= cols || used[static_cast<std::size_t>(j)]) return false;
        used[static_cast<std::size_t>(j)] = true;
    }
    return true;
}

Segment segment(long start, long end, int cluster) {
    Segment s;
    s.start_frame = start;
    s.end_frame = end;
    s.cluster = cluster;
    return s;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// The paper's accuracy and the cut scores

TEST_CASE("cuts in, near and between the truth intervals", "[evaluation]") {
    // Cuts 151, 301, 591 -> boundaries 150, 300, 590. 150 lies in [100, 200], 590 in [500, 600], 300
    // is 100 from [100, 200] (200 from [500, 600]). a = (0 + 100 + 0) / 1000, both intervals are
    // someone's nearest so e = 0, A = 0.9. Strict hits 150 and 590: P = 2/3, R = 1,
    // F1 = 2 (2/3) / (5/3) = 0.8, offsets |150 - 150| = 0 and |590 - 550| = 40 -> mean 20 frames
    // = 1/6 s. The tolerance (60 frames) widens to [40, 260] and [440, 660]: 300 is still out.
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({591, 151, 301}, 1000), two_cuts());
    CHECK(m.frames == 1000);
    CHECK(m.predicted_cuts == 3);
    CHECK(m.truth_cuts == 2);
    CHECK(m.false_alarm == Approx(0.1));
    CHECK(m.missed == Approx(0.0));
    CHECK(m.accuracy == Approx(0.9));
    for (const auto& scores : {m.strict, m.tolerant}) {
        CHECK(scores.hits == 2);
        CHECK(scores.precision == Approx(2.0 / 3.0));
        CHECK(scores.recall == Approx(1.0));
        CHECK(scores.f1 == Approx(0.8));
        CHECK(scores.mean_offset_frames == Approx(20.0));
        CHECK(scores.mean_offset_s == Approx(20.0 / 120.0));
    }
    CHECK(m.strict.tolerance_frames == 0);
    CHECK(m.tolerant.tolerance_frames == 60);
    CHECK(std::isnan(m.frame_accuracy));  // no segments given
}

TEST_CASE("no predicted cuts: every truth cut is missed by its distance to the nearer end", "[evaluation]") {
    // [100, 200] is 100 from the start (boundary 0) and 800 from the end (1000): 100.
    // [500, 600] is 500 from the start and 400 from the end: 400. e = 500 / 1000, a = 0, A = 0.5.
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({}, 1000), two_cuts());
    CHECK(m.predicted_cuts == 0);
    CHECK(m.false_alarm == Approx(0.0));
    CHECK(m.missed == Approx(0.5));
    CHECK(m.accuracy == Approx(0.5));
    CHECK(m.strict.hits == 0);
    CHECK(m.strict.precision == 0.0);
    CHECK(m.strict.recall == 0.0);
    CHECK(m.strict.f1 == 0.0);
    CHECK(std::isnan(m.strict.mean_offset_frames));
}

TEST_CASE("no truth cuts: every predicted cut costs its distance to the nearer end", "[evaluation]") {
    // Cuts 101 and 901 -> boundaries 100 (100 from the start) and 900 (100 from the end 1000):
    // a = 200 / 1000, e = 0, A = 0.8. Predictions but no truth: P = R = F1 = 0.
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({101, 901}, 1000), truth_with_cuts({}, 1000));
    CHECK(m.false_alarm == Approx(0.2));
    CHECK(m.missed == Approx(0.0));
    CHECK(m.accuracy == Approx(0.8));
    CHECK(m.strict.precision == 0.0);
    CHECK(m.strict.recall == 0.0);
    CHECK(m.strict.f1 == 0.0);

    // Nothing predicted and nothing to find is perfect.
    const TrialMetrics empty = mocapseg::evaluate_trial(prediction_with_cuts({}, 1000), truth_with_cuts({}, 1000));
    CHECK(empty.accuracy == 1.0);
    CHECK(empty.strict.precision == 1.0);
    CHECK(empty.strict.recall == 1.0);
    CHECK(empty.strict.f1 == 1.0);
    CHECK(empty.tolerant.f1 == 1.0);
}

TEST_CASE("duplicate predicted cuts count once", "[evaluation]") {
    // {151, 151, 591, 591} is {151, 591}: boundaries 150 and 590, both inside; A = 1, P = R = F1 = 1,
    // offsets 0 and 40 -> 20. Counted twice, P would be 1/2.
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({151, 591, 151, 591}, 1000), two_cuts());
    CHECK(m.predicted_cuts == 2);
    CHECK(m.accuracy == Approx(1.0));
    CHECK(m.strict.precision == Approx(1.0));
    CHECK(m.strict.recall == Approx(1.0));
    CHECK(m.strict.f1 == Approx(1.0));
    CHECK(m.strict.mean_offset_frames == Approx(20.0));
}

TEST_CASE("cuts outside the recording are clamped to its frames", "[evaluation]") {
    // -50 and 0 clamp to frame 1 (one cut, boundary 0), 5000 to frame 1000 (boundary 999).
    // Boundary 0 is 100 from [100, 200] (500 from [500, 600]); 999 is 399 from [500, 600].
    // a = (100 + 399) / 1000 = 0.499, each interval is someone's nearest: e = 0, A = 0.501.
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({-50, 0, 5000}, 1000), two_cuts());
    CHECK(m.predicted_cuts == 2);
    CHECK(m.false_alarm == Approx(0.499));
    CHECK(m.missed == Approx(0.0));
    CHECK(m.accuracy == Approx(0.501));
    CHECK(m.tolerant.hits == 0);
}

TEST_CASE("two predictions in one interval make one hit", "[evaluation]") {
    // Cuts 141 and 191 -> boundaries 140 and 190, both in [100, 200]: a = 0. [500, 600] is nobody's
    // nearest: missed by its distance to 190, 310 -> e = 0.31, A = 0.69. One hit: P = R = F1 = 1/2;
    // the hit is the one nearer the most likely frame 150 (offset 10, not 40).
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({141, 191}, 1000), two_cuts());
    CHECK(m.false_alarm == Approx(0.0));
    CHECK(m.missed == Approx(0.31));
    CHECK(m.accuracy == Approx(0.69));
    CHECK(m.strict.hits == 1);
    CHECK(m.strict.precision == Approx(0.5));
    CHECK(m.strict.recall == Approx(0.5));
    CHECK(m.strict.f1 == Approx(0.5));
    CHECK(m.strict.mean_offset_frames == Approx(10.0));
}

TEST_CASE("the tolerance turns a near miss into a hit", "[evaluation]") {
    // Cut 241 -> boundary 240, 40 after [100, 200]. Strict: no hit, P = R = F1 = 0. With 0.5 s at
    // 120 fps (60 frames) the interval widens to [40, 260]: a hit, offset |240 - 150| = 90 frames =
    // 0.75 s. a = 40 / 1000, e = 0, A = 0.96. At 30 fps the tolerance is 15 frames: still a miss.
    const TrialTruth truth = truth_with_cuts({{100, 150, 200, "walk"}}, 1000);
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({241}, 1000), truth);
    CHECK(m.accuracy == Approx(0.96));
    CHECK(m.strict.hits == 0);
    CHECK(m.strict.f1 == 0.0);
    CHECK(m.tolerant.hits == 1);
    CHECK(m.tolerant.precision == Approx(1.0));
    CHECK(m.tolerant.recall == Approx(1.0));
    CHECK(m.tolerant.f1 == Approx(1.0));
    CHECK(m.tolerant.mean_offset_frames == Approx(90.0));
    CHECK(m.tolerant.mean_offset_s == Approx(0.75));

    const TrialMetrics slow = mocapseg::evaluate_trial(prediction_with_cuts({241}, 1000, 30.0), truth);
    CHECK(slow.tolerant.tolerance_frames == 15);
    CHECK(slow.tolerant.hits == 0);

    mocapseg::EvalOptions wide;
    wide.tolerance_s = 1.0;  // 120 frames: [-20, 320]
    CHECK(mocapseg::evaluate_trial(prediction_with_cuts({241}, 1000), truth, wide).tolerant.hits == 1);
}

TEST_CASE("hits are a maximum one-to-one matching", "[evaluation]") {
    // Intervals [100, 200] (150) and [190, 300] (250); boundaries 120 and 195. Giving 195 to the
    // first interval (offset 45) would leave 120 without a partner; the maximum matching pairs
    // 120 with [100, 200] (30) and 195 with [190, 300] (55): 2 hits, mean offset 42.5.
    const TrialTruth truth = truth_with_cuts({{100, 150, 200, "a"}, {190, 250, 300, "b"}}, 1000);
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({196, 121}, 1000), truth);
    CHECK(m.strict.hits == 2);
    CHECK(m.strict.f1 == Approx(1.0));
    CHECK(m.strict.mean_offset_frames == Approx(42.5));
}

TEST_CASE("a nearest-interval tie goes to the interval listed first", "[evaluation]") {
    // Boundaries 110 (in [100, 200]) and 300, which is 100 from both [100, 200] and [400, 500]. The
    // tie goes to [100, 200], so [400, 500] is missed by its distance to 300: a = 100 / 1000,
    // e = 100 / 1000, A = 0.8 (had the tie gone to [400, 500], e would be 0).
    const TrialTruth truth = truth_with_cuts({{100, 150, 200, "a"}, {400, 450, 500, "b"}}, 1000);
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({111, 301}, 1000), truth);
    CHECK(m.false_alarm == Approx(0.1));
    CHECK(m.missed == Approx(0.1));
    CHECK(m.accuracy == Approx(0.8));
}

TEST_CASE("out-of-order triples give the interval from their min to their max", "[evaluation]") {
    const TruthCut jump{3881, 3840, 4000, "jump"};
    CHECK(jump.first() == 3840);
    CHECK(jump.last() == 4000);
    const TruthCut stand_still{1540, 1685, 1628, "stand_still"};
    CHECK(stand_still.first() == 1540);
    CHECK(stand_still.last() == 1685);
    // Boundary 3850 (cut 3851) lies in [3840, 4000] though it precedes the earliest frame 3881.
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({3851}, 8000), truth_with_cuts({jump}, 8000));
    CHECK(m.strict.hits == 1);
    CHECK(m.accuracy == Approx(1.0));
}

TEST_CASE("cut metrics are NaN without known truth cuts, frame counts must agree", "[evaluation]") {
    TrialTruth labels_only;
    labels_only.frames = 1000;
    labels_only.segments = {{"walk", 1, 1000}};
    const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({500}, 0), labels_only);
    CHECK(m.frames == 1000);  // taken from the truth
    CHECK(std::isnan(m.accuracy));
    CHECK(std::isnan(m.tolerant.f1));
    CHECK(std::isnan(m.frame_accuracy));  // the prediction has no segments

    CHECK_THROWS_WITH(mocapseg::evaluate_trial(prediction_with_cuts({500}, 999), labels_only),
                      Contains("999 frames") && Contains("1000"));
    TrialTruth nothing;
    nothing.has_cuts = true;
    CHECK_THROWS_WITH(mocapseg::evaluate_trial(prediction_with_cuts({500}, 0), nothing),
                      Contains("frame count is unknown"));
    CHECK_THROWS_WITH(mocapseg::evaluate_trial(prediction_with_cuts({500}, 1000, 0.0), two_cuts()),
                      Contains("frame rate"));
}

// ---------------------------------------------------------------------------------------------
// Hungarian algorithm

TEST_CASE("min-cost assignment on a square matrix with a known optimum", "[evaluation][hungarian]") {
    // Row 0 -> 1 (1), row 1 -> 0 (2), row 2 -> 2 (2): 5. The other five permutations cost 6, 6, 7,
    // 9 and 11.
    CountMatrix cost(3, 3);
    cost << 4, 1, 3,  //
        2, 0, 5,      //
        3, 2, 2;
    CHECK(mocapseg::min_cost_assignment(cost) == std::vector<Eigen::Index>{1, 0, 2});
}

TEST_CASE("min-cost assignment on rectangular matrices", "[evaluation][hungarian]") {
    // Wide: row 0 -> 1 (1), row 1 -> 0 (1): 2; column 2 is left over.
    CountMatrix wide(2, 3);
    wide << 5, 1, 9,  //
        1, 6, 2;
    CHECK(mocapseg::min_cost_assignment(wide) == std::vector<Eigen::Index>{1, 0});
    // Tall: row 0 -> 1 (3), row 1 -> 0 (2): 5; row 2 is left out (any use of it costs >= 6).
    CountMatrix tall(3, 2);
    tall << 7, 3,  //
        2, 8,      //
        4, 4;
    CHECK(mocapseg::min_cost_assignment(tall) == std::vector<Eigen::Index>{1, 0, -1});
    CHECK(mocapseg::min_cost_assignment(CountMatrix(0, 3)).empty());
    CHECK(mocapseg::min_cost_assignment(CountMatrix(2, 0)) == std::vector<Eigen::Index>{-1, -1});
}

TEST_CASE("max-weight assignment beats the greedy choice", "[evaluation][hungarian]") {
    // Greedy takes 9 then 1 (10); crossing gives 8 + 8 = 16.
    CountMatrix weight(2, 2);
    weight << 9, 8,  //
        8, 1;
    CHECK(mocapseg::max_weight_assignment(weight) == std::vector<Eigen::Index>{1, 0});
    CountMatrix wide(2, 3);
    wide << 9, 8, 0,  //
        8, 1, 0;
    CHECK(mocapseg::max_weight_assignment(wide) == std::vector<Eigen::Index>{1, 0});
}

TEST_CASE("min-cost assignment matches brute force on random matrices", "[evaluation][hungarian]") {
    std::mt19937 random(7);
    std::uniform_int_distribution<long> value(0, 50);
    for (const auto& [rows, cols] : std::vector<std::pair<int, int>>{{1, 1}, {4, 4}, {6, 6}, {3, 6}, {6, 3}, {5, 7}}) {
        for (int trial = 0; trial < 20; ++trial) {
            CountMatrix cost(rows, cols);
            for (Eigen::Index i = 0; i < rows; ++i)
                for (Eigen::Index j = 0; j < cols; ++j) cost(i, j) = value(random);
            const auto assignment = mocapseg::min_cost_assignment(cost);
            REQUIRE(assignment.size() == static_cast<std::size_t>(rows));
            REQUIRE(is_one_to_one(assignment, cols));
            const auto assigned = std::count_if(assignment.begin(), assignment.end(), [](auto j) { return j >= 0; });
            REQUIRE(assigned == std::min(rows, cols));
            const long best = rows <= cols ? brute_force_min_cost(cost) : brute_force_min_cost(cost.transpose());
            CHECK(cost_of(cost, assignment) == best);
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Frame accuracy

TEST_CASE("frame accuracy after the best matching of labels", "[evaluation][frames]") {
    // Truth over 10 frames: A 1-4, B 5-7, A 8-10.
    const std::vector<TruthSegment> truth{{"A", 1, 4}, {"B", 5, 7}, {"A", 8, 10}};
    // Predicted 7 on 1-3 and 9-10, 3 on 4-8. Confusion: 7 x A = 5 (1, 2, 3, 9, 10), 7 x B = 0,
    // 3 x A = 2 (4, 8), 3 x B = 3 (5, 6, 7). Best: 7 -> A, 3 -> B = 8 frames -> 0.8.
    CHECK(mocapseg::frame_accuracy({segment(1, 3, 7), segment(4, 8, 3), segment(9, 10, 7)}, truth, 10) ==
          Approx(0.8));
    // More predicted labels than true ones: 0 on 1-3 and 9, 1 on 4-8, 2 on 10. 0 x A = 4,
    // 1 x B = 3 (1 x A = 2, 2 x A = 1): 0 -> A, 1 -> B = 7 -> 0.7.
    CHECK(mocapseg::frame_accuracy({segment(1, 3, 0), segment(4, 8, 1), segment(9, 9, 0), segment(10, 10, 2)},
                                   truth, 10) == Approx(0.7));
    // One predicted label: it can take A (7 frames) -> 0.7.
    CHECK(mocapseg::frame_accuracy({segment(1, 10, 5)}, truth, 10) == Approx(0.7));
    // Frames 6-10 have no predicted segment and never agree: 0 x A = 4 -> 0.4.
    CHECK(mocapseg::frame_accuracy({segment(1, 5, 0)}, truth, 10) == Approx(0.4));
    // Perfect up to renaming.
    CHECK(mocapseg::frame_accuracy({segment(1, 4, 2), segment(5, 7, 0), segment(8, 10, 2)}, truth, 10) == 1.0);
    CHECK_THROWS_WITH(mocapseg::frame_accuracy({segment(1, 5, 0)}, truth, 0), Contains("frame count > 0"));
}

TEST_CASE("evaluate_trial reports frame accuracy when both sides have segments", "[evaluation][frames]") {
    TrialTruth truth = truth_with_cuts({{4, 4, 4, "A"}, {7, 7, 7, "B"}}, 10);
    truth.segments = {{"A", 1, 4}, {"B", 5, 7}, {"A", 8, 10}};
    Prediction prediction = prediction_with_cuts({4, 9}, 10);
    prediction.segments = {segment(1, 3, 7), segment(4, 8, 3), segment(9, 10, 7)};
    CHECK(mocapseg::evaluate_trial(prediction, truth).frame_accuracy == Approx(0.8));
}

TEST_CASE("the field list names every metric once, in output order, with its value", "[evaluation][fields]") {
    // Cuts 241, 591, 801 -> boundaries 240, 590, 800 against [100, 200] (150) and [500, 600] (550).
    // a = (40 + 0 + 200) / 1000 = 0.24, both intervals are someone's nearest so e = 0, A = 0.76.
    // Strict: only 590 hits (offset 40 frames = 1/3 s): P = 1/3, R = 1/2, F1 = (1/3) / (5/6) = 0.4.
    // Tolerant (60 frames: [40, 260], [440, 660]): 240 (offset 90) and 590 (40) hit: P = 2/3, R = 1,
    // F1 = 0.8, offset 65 frames = 65/120 s. Frames: walk 1-150, run 151-1000 against 0 on 1-240,
    // 1 on 241-1000: 150 + 760 agree -> 0.91.
    TrialTruth truth = two_cuts();
    truth.segments = {{"walk", 1, 150}, {"run", 151, 1000}};
    Prediction prediction = prediction_with_cuts({241, 591, 801}, 1000);
    prediction.segments = {segment(1, 240, 0), segment(241, 1000, 1)};
    const TrialMetrics m = mocapseg::evaluate_trial(prediction, truth);

    // The list flattened: names with their group ("strict.hits"), the short names that differ, values.
    std::vector<std::string> names, short_names;
    std::vector<double> values;
    const auto list = [&](const auto& metrics, const std::string& prefix, const auto& self) -> void {
        std::decay_t<decltype(metrics)>::fields([&](auto member, const mocapseg::MetricField& field) {
            const auto& value = metrics.*member;
            if constexpr (std::is_same_v<std::decay_t<decltype(value)>, mocapseg::CutScores>) {
                self(value, prefix + field.name + ".", self);
            } else {
                names.push_back(prefix + field.name);
                if (std::string(field.short_name()) != field.name) short_names.push_back(names.back() + "=" + field.short_name());
                values.push_back(static_cast<double>(value));
            }
        });
    };
    list(m, "", list);

    const std::vector<std::string> scores{"tolerance_frames", "hits", "precision", "recall", "f1",
                                          "mean_offset_frames", "mean_offset_s"};
    std::vector<std::string> expected_names{"frames", "predicted_cuts", "truth_cuts", "accuracy", "false_alarm", "missed"};
    for (const char* group : {"strict.", "tolerant."})
        for (const std::string& score : scores) expected_names.push_back(group + score);
    expected_names.push_back("frame_accuracy");
    CHECK(names == expected_names);
    CHECK(short_names == std::vector<std::string>{"accuracy=A", "false_alarm=a", "missed=e"});
    const std::vector<double> expected_values{1000, 3, 2, 0.76, 0.24, 0.0,
                                              0, 1, 1.0 / 3.0, 0.5, 0.4, 40, 40.0 / 120.0,     // strict
                                              60, 2, 2.0 / 3.0, 1.0, 0.8, 65, 65.0 / 120.0,    // tolerant
                                              0.91};
    REQUIRE(values.size() == expected_values.size());
    for (std::size_t i = 0; i < values.size(); ++i) {
        INFO(names[i]);
        CHECK(values[i] == Approx(expected_values[i]).margin(1e-12));
    }
}

// ---------------------------------------------------------------------------------------------
// Several trials

TEST_CASE("evaluate gives one row per trial and their plain mean", "[evaluation]") {
    mocapseg::TruthSet truth;
    truth["86_01"] = two_cuts();
    truth["86_02"] = truth_with_cuts({{100, 150, 200, "walk"}}, 1000);
    truth["86_02"].segments = {{"walk", 1, 150}, {"run", 151, 1000}};
    std::map<std::string, Prediction> predictions;
    predictions["86_01"] = prediction_with_cuts({591, 151, 301}, 1000);  // A 0.9, strict F1 0.8, offset 20
    predictions["86_02"] = prediction_with_cuts({241}, 1000);            // A 0.96, strict F1 0, no offset
    predictions["86_02"].segments = {segment(1, 240, 0), segment(241, 1000, 1)};  // 910 of 1000 frames agree

    const mocapseg::Evaluation e = mocapseg::evaluate(predictions, truth);
    REQUIRE(e.trials.size() == 2);
    CHECK(e.trials[0].trial == "86_01");
    CHECK(e.trials[1].trial == "86_02");
    CHECK(e.trials[1].metrics.frame_accuracy == Approx(0.91));
    CHECK(e.mean.accuracy == Approx((0.9 + 0.96) / 2));
    CHECK(e.mean.strict.f1 == Approx(0.4));
    CHECK(e.mean.tolerant.f1 == Approx((0.8 + 1.0) / 2));
    CHECK(e.mean.strict.mean_offset_frames == Approx(20.0));  // 86_02 has no strict hit: skipped
    CHECK(e.mean.tolerant.mean_offset_frames == Approx((20.0 + 90.0) / 2));
    CHECK(e.mean.frame_accuracy == Approx(0.91));              // only 86_02 has segments
    CHECK(e.mean.frames == 2000);                              // counts are summed
    CHECK(e.mean.predicted_cuts == 4);
    CHECK(e.mean.truth_cuts == 3);
    CHECK(e.mean.tolerant.hits == 3);

    CHECK(std::isnan(mocapseg::mean_of({}).accuracy));

    predictions["86_99"] = prediction_with_cuts({100}, 1000);
    CHECK_THROWS_WITH(mocapseg::evaluate(predictions, truth), Contains("86_99"));
    predictions.erase("86_99");
    predictions["86_01"].frames = 999;
    CHECK_THROWS_WITH(mocapseg::evaluate(predictions, truth), Contains("trial 86_01") && Contains("999"));
}

TEST_CASE("to_prediction and trial_name take what a segmentation gives", "[evaluation]") {
    mocapseg::Segmentation result;
    result.frames = 1000;
    result.fps = 60.0;
    result.cuts = {{151, 2.5}, {591, 9.8}};
    result.segments = {segment(1, 150, 0), segment(151, 590, 1), segment(591, 1000, 0)};
    const Prediction p = mocapseg::to_prediction(result);
    CHECK(p.frames == 1000);
    CHECK(p.fps == 60.0);
    CHECK(p.cuts == std::vector<long>{151, 591});
    REQUIRE(p.segments.size() == 3);
    CHECK(p.segments[1].start_frame == 151);
    CHECK(mocapseg::trial_name("/data/cmu86/86_01.amc") == "86_01");
    CHECK(mocapseg::trial_name("walk.bvh") == "walk");
}

// ---------------------------------------------------------------------------------------------
// Readers

TEST_CASE("the cut table: CRLF, trailing spaces, blank lines, out-of-order triples", "[evaluation][read]") {
    const mocapseg::TruthSet truth = mocapseg::read_truth(test_data("truth_cuts.tsv"));
    REQUIRE(truth.size() == 2);
    const TrialTruth& t1 = truth.at("86_01");
    CHECK(t1.has_cuts);
    CHECK(t1.frames == 0);  // this format does not say
    CHECK(t1.segments.empty());
    REQUIRE(t1.cuts.size() == 2);
    CHECK(t1.cuts[0] == TruthCut{100, 150, 200, "walk"});
    CHECK(t1.cuts[1] == TruthCut{3881, 3840, 4000, "jump"});
    CHECK(t1.cuts[1].first() == 3840);
    CHECK(t1.cuts[1].last() == 4000);
    REQUIRE(truth.at("86_02").cuts.size() == 1);
    CHECK(truth.at("86_02").cuts[0] == TruthCut{50, 60, 70, "run"});
}

TEST_CASE("ACA's block file: the last line of a block is the end, not a cut", "[evaluation][read]") {
    const mocapseg::TruthSet truth = mocapseg::read_truth(test_data("truth_blocks.txt"));
    REQUIRE(truth.size() == 2);
    const TrialTruth& t1 = truth.at("86_01");
    CHECK(t1.has_cuts);
    CHECK(t1.frames == 5000);
    REQUIRE(t1.cuts.size() == 2);
    CHECK(t1.cuts[0] == TruthCut{100, 150, 200, "walk"});
    CHECK(t1.cuts[1] == TruthCut{3881, 3840, 4000, "jump"});
    // Segments end at the most likely frames, the last at the frame count.
    const std::vector<TruthSegment> segments{{"walk", 1, 150}, {"jump", 151, 3840}, {"punch", 3841, 5000}};
    CHECK(t1.segments == segments);
    CHECK(truth.at("86_02").frames == 90);
    CHECK(truth.at("86_02").cuts.size() == 1);
}

TEST_CASE("the label table gives segments and the frame count", "[evaluation][read]") {
    const mocapseg::TruthSet truth = mocapseg::read_truth(test_data("truth_labels.tsv"));
    REQUIRE(truth.size() == 2);
    const TrialTruth& t1 = truth.at("86_01");
    CHECK_FALSE(t1.has_cuts);
    CHECK(t1.frames == 5000);
    const std::vector<TruthSegment> segments{{"walk", 1, 150}, {"jump", 151, 3840}, {"punch", 3841, 5000}};
    CHECK(t1.segments == segments);
    CHECK(truth.at("86_02").frames == 90);
}

TEST_CASE("merging truth files fills what each lacks and refuses disagreements", "[evaluation][read]") {
    const auto cuts = mocapseg::read_truth(test_data("truth_cuts.tsv"));
    const auto blocks = mocapseg::read_truth(test_data("truth_blocks.txt"));
    const auto labels = mocapseg::read_truth(test_data("truth_labels.tsv"));
    const mocapseg::TruthSet merged = mocapseg::merge_truth(mocapseg::merge_truth(cuts, labels), blocks);
    const TrialTruth& t1 = merged.at("86_01");
    CHECK(t1.has_cuts);
    CHECK(t1.cuts == blocks.at("86_01").cuts);
    CHECK(t1.frames == 5000);
    CHECK(t1.segments == labels.at("86_01").segments);

    mocapseg::TruthSet other = cuts;
    other["86_01"].cuts[0].latest = 201;
    CHECK_THROWS_WITH(mocapseg::merge_truth(other, blocks), Contains("cuts of trial 86_01"));
    mocapseg::TruthSet longer = labels;
    longer["86_02"].frames = 91;
    CHECK_THROWS_WITH(mocapseg::merge_truth(blocks, longer), Contains("frame count of trial 86_02"));
}

TEST_CASE("malformed truth files name the file and line", "[evaluation][read]") {
    const auto read = [](const std::string& name) { return mocapseg::read_truth(test_data(name)); };
    CHECK_THROWS_WITH(read("truth_bad_columns.tsv"), Contains("truth_bad_columns.tsv:3") && Contains("6 tab-separated columns, found 5"));
    CHECK_THROWS_WITH(read("truth_bad_frame.tsv"), Contains("truth_bad_frame.tsv:2") && Contains("most_likely, found 'abc'"));
    CHECK_THROWS_WITH(read("truth_bad_index.tsv"), Contains("truth_bad_index.tsv:3") && Contains("cut_index 2, found '3'"));
    CHECK_THROWS_WITH(read("truth_bad_gap.tsv"), Contains("truth_bad_gap.tsv:3") && Contains("start_frame 151"));
    CHECK_THROWS_WITH(read("truth_bad_header.tsv"), Contains("truth_bad_header.tsv:1") && Contains("end_frame"));
    CHECK_THROWS_WITH(read("truth_bad_end.txt"), Contains("truth_bad_end.txt:4") && Contains("5000 4999 5000"));
    CHECK_THROWS_WITH(read("truth_bad_fields.txt"), Contains("truth_bad_fields.txt:3") && Contains("found 3 fields"));
    CHECK_THROWS_WITH(read("truth_bad_order.txt"), Contains("truth_bad_order.txt:3") && Contains("after 150, found 140"));
    CHECK_THROWS_WITH(read("truth_bad_format.tsv"), Contains("truth_bad_format.tsv:3") && Contains("'trial,cut_index,earliest'"));
    CHECK_THROWS_WITH(read("truth_empty.tsv"), Contains("truth_empty.tsv") && Contains("empty file"));
    CHECK_THROWS_WITH(read("truth_missing.tsv"), Contains("truth_missing.tsv") && Contains("cannot open"));
}

TEST_CASE("truth from a stream, and block errors", "[evaluation][read]") {
    std::istringstream two_blocks("86 01\nwalk 10 20 30\nrun 50 50 50\n86 01\nrun 50 50 50\n");
    CHECK_THROWS_WITH(mocapseg::read_truth(two_blocks, "inline"), Contains("inline:4") && Contains("second block 86_01"));
    std::istringstream headless("walk 10 20 30\n");
    CHECK_THROWS_WITH(mocapseg::read_truth(headless, "inline"), Contains("inline:1"));
    std::istringstream empty_block("86 01\n\n86 02\nrun 50 50 50\n");
    CHECK_THROWS_WITH(mocapseg::read_truth(empty_block, "inline"), Contains("inline:1") && Contains("found none"));
    std::istringstream zero_frame("trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n"
                                  "86_01\t1\t0\t5\t9\twalk\n");
    CHECK_THROWS_WITH(mocapseg::read_truth(zero_frame, "inline"), Contains("inline:2") && Contains(">= 1"));
    std::istringstream only_end("86 07\nwalk 800 800 800\n");
    const auto truth = mocapseg::read_truth(only_end, "inline");
    CHECK(truth.at("86_07").has_cuts);
    CHECK(truth.at("86_07").cuts.empty());
    CHECK(truth.at("86_07").frames == 800);
}

// ---------------------------------------------------------------------------------------------
// The real ground truth of CMU subject 86

TEST_CASE("the CMU subject-86 truth files", "[evaluation][cmu]") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const auto barbic = mocapseg::read_truth(cmu_data("truth/barbic2004.tsv"));
    const auto mocap = mocapseg::read_truth(cmu_data("truth/aca_mocap.txt"));
    const auto labels = mocapseg::read_truth(cmu_data("truth/aca_labels.tsv"));
    CHECK(barbic.size() == 14);
    CHECK(mocap.size() == 14);
    CHECK(labels.size() == 14);

    const TrialTruth& first = barbic.at("86_01");
    REQUIRE(first.cuts.size() == 6);
    CHECK(first.cuts[0].first() == 500);
    CHECK(first.cuts[0].last() == 600);
    const TruthCut& jump = barbic.at("86_05").cuts[3];
    CHECK(jump == TruthCut{3881, 3840, 4000, "jump"});
    CHECK(jump.first() == 3840);
    CHECK(jump.last() == 4000);

    // Lengths from SOURCES.md.
    const std::map<std::string, long> frames{{"86_01", 4579}, {"86_02", 10617}, {"86_03", 8401}, {"86_04", 10078},
                                             {"86_05", 8340}, {"86_06", 9939},  {"86_07", 8702}, {"86_08", 9206},
                                             {"86_09", 4794}, {"86_10", 7583},  {"86_11", 5674}, {"86_12", 8856},
                                             {"86_13", 6221}, {"86_14", 6055}};
    for (const auto& [trial, count] : frames) {
        INFO(trial);
        CHECK(mocap.at(trial).cuts == barbic.at(trial).cuts);
        CHECK(mocap.at(trial).segments == labels.at(trial).segments);
        CHECK(mocap.at(trial).frames == count);
        CHECK(labels.at(trial).frames == count);
    }
    const auto& segments = labels.at("86_01").segments;
    REQUIRE(segments.size() == 7);
    CHECK(segments.front().start_frame == 1);
    CHECK(segments.back().end_frame == 4579);
    for (std::size_t s = 1; s < segments.size(); ++s) CHECK(segments[s].start_frame == segments[s - 1].end_frame + 1);
    CHECK_NOTHROW(mocapseg::merge_truth(mocapseg::merge_truth(barbic, labels), mocap));
}

TEST_CASE("the ACA labelling, offered as a prediction, scores perfectly", "[evaluation][cmu]") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    // Checks the frame conventions end to end: a segment starting one frame after a most likely
    // frame is an exact cut.
    const auto truth = mocapseg::merge_truth(mocapseg::read_truth(cmu_data("truth/barbic2004.tsv")),
                                             mocapseg::read_truth(cmu_data("truth/aca_labels.tsv")));
    std::map<std::string, Prediction> predictions;
    for (const auto& [trial, known] : truth) {
        Prediction& p = predictions[trial];
        std::vector<std::string> names;
        for (const TruthSegment& s : known.segments) {
            const auto name = std::find(names.begin(), names.end(), s.label);
            const auto label = static_cast<int>(name - names.begin());
            if (name == names.end()) names.push_back(s.label);
            p.segments.push_back(segment(s.start_frame, s.end_frame, label));
            if (s.start_frame > 1) p.cuts.push_back(s.start_frame);
        }
    }
    const mocapseg::Evaluation e = mocapseg::evaluate(predictions, truth);
    REQUIRE(e.trials.size() == 14);
    CHECK(e.mean.accuracy == 1.0);
    CHECK(e.mean.strict.f1 == 1.0);
    CHECK(e.mean.strict.mean_offset_frames == 0.0);
    CHECK(e.mean.frame_accuracy == 1.0);
    CHECK(e.mean.truth_cuts == 108);  // the data rows of barbic2004.tsv
}

// ---------------------------------------------------------------------------------------------
// Issue 13: bounded time and no overflow

namespace {

double seconds_to_evaluate(const Prediction& prediction, const TrialTruth& truth, const mocapseg::EvalOptions& options,
                           TrialMetrics& metrics) {
    const auto start = std::chrono::steady_clock::now();
    metrics = mocapseg::evaluate_trial(prediction, truth, options);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST_CASE("thousands of truth cuts evaluate in well under a second", "[evaluation]") {
    for (const long n : {2000L, 5000L}) {
        INFO(n << " cuts");
        // Truth cut i: [100 i - 5, 100 i + 5], most likely 100 i; predicted cut at boundary 100 i + 2.
        std::vector<TruthCut> cuts;
        std::vector<long> predicted;
        for (long i = 1; i <= n; ++i) {
            cuts.push_back({100 * i - 5, 100 * i, 100 * i + 5, "x"});
            predicted.push_back(100 * i + 3);
        }
        const long frames = 100 * (n + 1);
        TrialMetrics m;
        mocapseg::EvalOptions wide;
        wide.tolerance_s = 1000.0;   // 120,000 frames: every cut competes with every other, one group
        CHECK(seconds_to_evaluate(prediction_with_cuts(predicted, frames), truth_with_cuts(cuts, frames), {}, m) < 1.0 * test_support::sanitizer_slowdown);
        CHECK(m.strict.hits == n);
        CHECK(m.strict.mean_offset_frames == Approx(2.0));
        CHECK(m.accuracy == Approx(1.0));
        CHECK(seconds_to_evaluate(prediction_with_cuts(predicted, frames), truth_with_cuts(cuts, frames), wide, m) < 2.0 * test_support::sanitizer_slowdown);
        CHECK(m.tolerant.hits == n);   // a maximum matching even when greedy
        CHECK(m.tolerant.recall == Approx(1.0));
        // Twice as many predictions as truth cuts, every other one far off: half are hits.
        std::vector<long> doubled = predicted;
        for (long i = 1; i <= n; ++i) doubled.push_back(100 * i + 51);
        CHECK(seconds_to_evaluate(prediction_with_cuts(doubled, frames), truth_with_cuts(cuts, frames), {}, m) < 1.0 * test_support::sanitizer_slowdown);
        CHECK(m.strict.hits == n);
        CHECK(m.strict.precision == Approx(0.5));
        CHECK(m.false_alarm == Approx(static_cast<double>(n * 45) / static_cast<double>(frames)));
    }
}

TEST_CASE("grouped matching gives the hits and offsets of one global assignment", "[evaluation]") {
    // Reference: the min-cost assignment over all pairs (inadmissible ones costing more than any sum).
    std::mt19937 random(13);
    for (int trial = 0; trial < 300; ++trial) {
        const long frames = 2000;
        std::uniform_int_distribution<long> frame(1, frames), width(0, 60), count(0, 12);
        std::vector<TruthCut> cuts;
        for (long c = count(random); c > 0; --c) {
            const long a = frame(random), b = a + width(random), most = std::uniform_int_distribution<long>(a, b)(random);
            cuts.push_back({a, most, b, "x"});
        }
        std::vector<long> predicted;
        for (long c = count(random); c > 0; --c) predicted.push_back(frame(random));
        mocapseg::EvalOptions options;
        options.tolerance_s = static_cast<double>(width(random)) / 120.0;
        const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts(predicted, frames), truth_with_cuts(cuts, frames), options);
        std::vector<long> boundaries;
        for (const long cut : predicted) boundaries.push_back(cut - 1);
        std::sort(boundaries.begin(), boundaries.end());
        boundaries.erase(std::unique(boundaries.begin(), boundaries.end()), boundaries.end());
        const long tolerance = std::lround(options.tolerance_s * 120.0);
        const auto rows = static_cast<Eigen::Index>(boundaries.size()), cols = static_cast<Eigen::Index>(cuts.size());
        const long inadmissible = 10000L * (std::min(rows, cols) + 1);
        CountMatrix cost(rows, cols);
        for (Eigen::Index i = 0; i < rows; ++i)
            for (Eigen::Index j = 0; j < cols; ++j) {
                const long b = boundaries[static_cast<std::size_t>(i)];
                const TruthCut& c = cuts[static_cast<std::size_t>(j)];
                cost(i, j) = b >= c.first() - tolerance && b <= c.last() + tolerance ? std::abs(b - c.most_likely) : inadmissible;
            }
        long hits = 0, offsets = 0;
        const auto assignment = mocapseg::min_cost_assignment(cost);
        for (Eigen::Index i = 0; i < rows; ++i) {
            const Eigen::Index j = assignment[static_cast<std::size_t>(i)];
            if (j >= 0 && cost(i, j) < inadmissible) {
                ++hits;
                offsets += cost(i, j);
            }
        }
        INFO("trial " << trial);
        REQUIRE(m.tolerant.hits == hits);
        if (hits > 0) CHECK(m.tolerant.mean_offset_frames == Approx(static_cast<double>(offsets) / static_cast<double>(hits)));
        // The nearest interval of each boundary, ties to the first listed, by brute force.
        if (cuts.empty() || boundaries.empty()) continue;
        double false_alarm = 0;
        std::vector<bool> found(cuts.size(), false);
        for (const long b : boundaries) {
            std::size_t best = 0;
            const auto d = [&](std::size_t t) { return std::max({0L, cuts[t].first() - b, b - cuts[t].last()}); };
            for (std::size_t t = 1; t < cuts.size(); ++t)
                if (d(t) < d(best)) best = t;
            false_alarm += static_cast<double>(d(best));
            found[best] = true;
        }
        double missed = 0;
        for (std::size_t t = 0; t < cuts.size(); ++t) {
            if (found[t]) continue;
            long best = std::numeric_limits<long>::max();
            for (const long b : boundaries) best = std::min(best, std::max({0L, cuts[t].first() - b, b - cuts[t].last()}));
            missed += static_cast<double>(best);
        }
        CHECK(m.false_alarm == Approx(false_alarm / frames));
        CHECK(m.missed == Approx(missed / frames));
    }
}

TEST_CASE("truth frames up to LONG_MAX and huge tolerances do not overflow", "[evaluation]") {
    const long huge = std::numeric_limits<long>::max();
    // [500, huge] holds boundary 899 (cut 900): a hit, offset |899 - 500| = 399; nothing is missed.
    const TrialTruth open_ended = truth_with_cuts({{500, 500, huge, "x"}}, 1000);
    mocapseg::EvalOptions endless;
    endless.tolerance_s = std::numeric_limits<double>::infinity();
    for (const auto& options : {mocapseg::EvalOptions{}, endless}) {
        const TrialMetrics m = mocapseg::evaluate_trial(prediction_with_cuts({900}, 1000), open_ended, options);
        CHECK(m.strict.hits == 1);
        CHECK(m.tolerant.hits == 1);
        CHECK(m.strict.mean_offset_frames == Approx(399.0));
        CHECK(m.accuracy == Approx(1.0));
    }
    // A cut far past the end is another recording's: refused, not scored as a huge miss.
    const TrialTruth beyond = truth_with_cuts({{huge, huge, huge, "x"}, {huge - 1, huge, huge, "y"}}, 1000);
    CHECK_THROWS_WITH(mocapseg::evaluate_trial(prediction_with_cuts({900}, 1000), beyond, endless),
                      Contains("truth cut 1") && Contains("past the recording's 1000 frames"));
}

TEST_CASE("cut truth lying past the end of the recording is refused, as a label table's frame count is", "[evaluation]") {
    // The cut table gives no frame count; its second interval is [500, 600]. A 1000-frame take is
    // fine, so is a 550-frame one (the interval starts inside), a 400-frame one is another recording.
    TrialTruth cuts_only = two_cuts();
    cuts_only.frames = 0;
    CHECK_NOTHROW(mocapseg::evaluate_trial(prediction_with_cuts({151}, 1000), cuts_only));
    CHECK_NOTHROW(mocapseg::evaluate_trial(prediction_with_cuts({151}, 550), cuts_only));
    CHECK_THROWS_WITH(mocapseg::evaluate_trial(prediction_with_cuts({151}, 400), cuts_only),
                      Contains("truth cut 2 (frames 500 to 600)") && Contains("400 frames"));
}

TEST_CASE("truth files: a byte order mark is skipped, a NUL in a label is an error", "[evaluation][read]") {
    const std::string table = "trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n86_01\t1\t10\t20\t30\twalk\n";
    std::istringstream plain(table), with_bom("\xEF\xBB\xBF" + table);
    const auto bom = mocapseg::read_truth(with_bom, "bom.tsv");
    const auto expected = mocapseg::read_truth(plain, "plain.tsv");
    REQUIRE(bom.size() == 1);
    CHECK(bom.begin()->first == "86_01");
    CHECK(bom.at("86_01").cuts == expected.at("86_01").cuts);
    std::istringstream nul("trial\tcut_index\tearliest\tmost_likely\tlatest\tlabel_before_cut\n86_01\t1\t10\t20\t30\twa" +
                           std::string(1, '\0') + "lk\n");
    CHECK_THROWS_WITH(mocapseg::read_truth(nul, "nul.tsv"), "nul.tsv:2: expected text, found a NUL byte (binary data?)");
    std::istringstream blocks("\xEF\xBB\xBF" "86 01\nwalk 10 20 30\nrun 50 50 50\n");
    CHECK(mocapseg::read_truth(blocks, "bom.txt").at("86_01").cuts.size() == 1);
}

TEST_CASE("a long offending line is quoted by its first 80 characters", "[evaluation][read]") {
    std::istringstream header(std::string(500000, 'h') + "\n");
    try {
        mocapseg::read_truth(header, "long.tsv");
        FAIL("no error");
    } catch (const mocapseg::Error& e) {
        const std::string message = e.what();
        CHECK(message.size() < 300);
        CHECK(message.find("long.tsv:1: expected a header") == 0);
        CHECK(message.find("'" + std::string(80, 'h') + "\xE2\x80\xA6'") != std::string::npos);
    }
    // A line longer than the readers take is refused before it is held.
    std::istringstream huge(std::string(3 << 20, 'x'));
    CHECK_THROWS_WITH(mocapseg::read_truth(huge, "huge.tsv"), "huge.tsv:1: expected lines shorter than 1 MiB, found a longer one");
}

TEST_CASE("a label table segment ending at LONG_MAX ends the trial", "[evaluation][read]") {
    std::istringstream in("trial\tsegment_index\tlabel\tstart_frame\tend_frame\n86_01\t1\twalk\t1\t9223372036854775807\n"
                          "86_01\t2\trun\t1\t5\n");
    CHECK_THROWS_WITH(mocapseg::read_truth(in, "max.tsv"),
                      "max.tsv:3: expected no segment after one that ends at frame 9223372036854775807");
}
