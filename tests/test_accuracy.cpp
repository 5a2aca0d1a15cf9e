// SPDX-License-Identifier: MIT
// Guards the README's accuracy tables: both methods on the four development recordings (CMU 86_01,
// 86_09: Barbič et al.'s cuts; 13_29, 14_14: Fox et al.'s exercise labels) and on the synthetic
// sample, against the human-marked cuts. Bounds are the measured values minus 0.01, so accuracy
// cannot silently regress. Also: the kernel method's cuts at 120, 60 and 30 fps, a one-hour
// recording chained from the four, the behaviours of both methods against the human labels, and the
// derived sets of short behaviours (trimmed takes, shortened behaviours, splice controls).
#include "derived_sets.hpp"
#include "test_support.hpp"

#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/features/motion_source.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <set>

namespace {

struct Expected {
    const char* trial;
    double accuracy;   // A, measured
    double f1;         // F1 at 0.5 s, measured
};

std::vector<std::string> development_files() {
    return {test_support::cmu_data("86_01.amc"), test_support::cmu_data("86_09.amc"), test_support::exercise_data("13_29.amc"),
            test_support::exercise_data("14_14.amc")};
}

mocapseg::TruthSet development_truth() {
    mocapseg::TruthSet truth;
    for (const std::string& file : {test_support::cmu_data("truth/barbic2004.tsv"), test_support::cmu_data("truth/aca_labels.tsv"),
                                    test_support::exercise_data("truth/fox2014_cuts.tsv"),
                                    test_support::exercise_data("truth/fox2014_labels.tsv")})
        truth = mocapseg::merge_truth(std::move(truth), mocapseg::read_truth(file));
    return truth;
}

mocapseg::Evaluation evaluate_files(const std::vector<std::string>& motions, const mocapseg::TruthSet& truth,
                                    const mocapseg::Options& options) {
    std::map<std::string, mocapseg::Prediction> predictions;
    for (const std::string& motion : motions)
        predictions[mocapseg::trial_name(motion)] = mocapseg::to_prediction(mocapseg::segment_file(motion, options));
    return mocapseg::evaluate(predictions, truth);
}

// Each recording, each source's mean and the overall mean at least the measured values - 0.01.
void check_table(const mocapseg::Evaluation& e, const std::vector<Expected>& expected, const Expected& mean) {
    REQUIRE(e.trials.size() == expected.size());
    for (const Expected& x : expected)
        for (const mocapseg::TrialEvaluation& t : e.trials)
            if (t.trial == x.trial) {
                INFO(t.trial << ": A " << t.metrics.accuracy << ", F1 at 0.5 s " << t.metrics.tolerant.f1);
                CHECK(t.metrics.accuracy >= x.accuracy - 0.01);
                CHECK(t.metrics.tolerant.f1 >= x.f1 - 0.01);
            }
    INFO("mean A " << e.mean.accuracy << ", F1 at 0.5 s " << e.mean.tolerant.f1);
    CHECK(e.mean.accuracy >= mean.accuracy - 0.01);
    CHECK(e.mean.tolerant.f1 >= mean.f1 - 0.01);
}

mocapseg::Options paper() {
    mocapseg::Options o;
    o.method = mocapseg::Method::paper;
    return o;
}

// The feature rows of a motion file, every `step`-th frame.
Eigen::MatrixXd features_of(const std::string& path, int step = 1) {
    mocapseg::MotionSource source(path);
    std::vector<double> row(static_cast<std::size_t>(source.dimension()));
    std::vector<Eigen::VectorXd> rows;
    for (long f = 0; source.next(row.data()); ++f)
        if (f % step == 0) rows.push_back(Eigen::Map<Eigen::VectorXd>(row.data(), source.dimension()));
    Eigen::MatrixXd x(static_cast<Eigen::Index>(rows.size()), source.dimension());
    for (std::size_t f = 0; f < rows.size(); ++f) x.row(static_cast<Eigen::Index>(f)) = rows[f].transpose();
    return x;
}

}  // namespace

TEST_CASE("kernel method (default) on the four development recordings keeps its measured accuracy") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const mocapseg::Evaluation e = evaluate_files(development_files(), development_truth(), mocapseg::Options{});
    check_table(e, {{"86_01", 0.9924, 1.0}, {"86_09", 0.9239, 0.889}, {"13_29", 0.9819, 1.0}, {"14_14", 0.9968, 1.0}},
                {"mean", 0.9737, 0.972});
    // No recording below F1 0.8 (issue 11's target), and each source's mean.
    for (const mocapseg::TrialEvaluation& t : e.trials) CHECK(t.metrics.tolerant.f1 >= 0.8);
    const auto mean_of = [&](const char* a, const char* b, auto metric) {
        double sum = 0;
        for (const mocapseg::TrialEvaluation& t : e.trials)
            if (t.trial == a || t.trial == b) sum += metric(t.metrics);
        return sum / 2;
    };
    const auto accuracy = [](const mocapseg::TrialMetrics& m) { return m.accuracy; };
    const auto f1 = [](const mocapseg::TrialMetrics& m) { return m.tolerant.f1; };
    CHECK(mean_of("86_01", "86_09", accuracy) >= 0.958 - 0.01);
    CHECK(mean_of("86_01", "86_09", f1) >= 0.944 - 0.01);
    CHECK(mean_of("13_29", "14_14", accuracy) >= 0.989 - 0.01);
    CHECK(mean_of("13_29", "14_14", f1) >= 1.0 - 0.01);
}

TEST_CASE("the paper's method (method paper) is as it was: the same numbers on the four recordings") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const mocapseg::Evaluation e = evaluate_files(development_files(), development_truth(), paper());
    check_table(e, {{"86_01", 0.9989, 1.0}, {"86_09", 0.9239, 0.889}, {"13_29", 0.9397, 0.600}, {"14_14", 0.8620, 0.909}},
                {"mean", 0.9311, 0.849});
}

TEST_CASE("both methods find the synthetic sample's cuts") {
    const mocapseg::TruthSet truth = mocapseg::read_truth(test_support::sample_data("sample_truth.tsv"));
    const mocapseg::Evaluation kernel = evaluate_files({test_support::sample_data("sample.amc")}, truth, mocapseg::Options{});
    CHECK(kernel.mean.accuracy >= 1.0 - 0.01);
    CHECK(kernel.mean.tolerant.f1 >= 1.0 - 0.01);
    const mocapseg::Evaluation published = evaluate_files({test_support::sample_data("sample.amc")}, truth, paper());
    CHECK(published.mean.accuracy >= 0.9956 - 0.01);
    CHECK(published.mean.tolerant.f1 >= 1.0 - 0.01);
}

TEST_CASE("kernel method: 86_01 and 13_29 at 120, 60 and 30 fps give the same cuts within 0.25 s") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    for (const std::string& file : {test_support::cmu_data("86_01.amc"), test_support::exercise_data("13_29.amc")}) {
        const mocapseg::Segmentation full = mocapseg::segment(features_of(file), 120.0, mocapseg::Options{});
        REQUIRE(full.cuts.size() >= 5);
        for (const int step : {2, 4}) {   // as a 60 or 30 fps BVH would hold the same motion
            const mocapseg::Segmentation low = mocapseg::segment(features_of(file, step), 120.0 / step, mocapseg::Options{});
            INFO(file << " at " << 120 / step << " fps");
            REQUIRE(low.cuts.size() == full.cuts.size());
            for (std::size_t c = 0; c < full.cuts.size(); ++c) CHECK(std::abs(low.cuts[c].time_s - full.cuts[c].time_s) <= 0.25);
        }
    }
}

TEST_CASE("kernel method: a one-hour recording chained from the four scores within 0.05 F1 of its parts") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const mocapseg::TruthSet truth = development_truth();
    const std::vector<std::string> files = development_files();
    std::vector<Eigen::MatrixXd> parts;
    for (const std::string& file : files) parts.push_back(features_of(file));
    const mocapseg::Evaluation separate = evaluate_files(files, truth, mocapseg::Options{});

    // The four end to end, again and again, until an hour (432,000 frames at 120 fps) is reached;
    // truth: each part's cuts shifted, and a cut at every junction (its frames: the last of a part).
    mocapseg::Segmenter segmenter(mocapseg::Options{}, 56, 120.0);
    mocapseg::TrialTruth chained;
    chained.has_cuts = true;
    long frames = 0;
    for (int round = 0; frames < 432000; ++round)
        for (std::size_t p = 0; p < parts.size(); ++p) {
            if (frames > 0) chained.cuts.push_back({frames, frames, frames, "junction"});
            for (const mocapseg::TruthCut& cut : truth.at(mocapseg::trial_name(files[p])).cuts)
                chained.cuts.push_back({cut.earliest + frames, cut.most_likely + frames, cut.latest + frames, cut.label_before});
            const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = parts[p];
            for (Eigen::Index f = 0; f < rows.rows(); ++f) segmenter.push(rows.row(f).data());
            frames += static_cast<long>(rows.rows());
        }
    chained.frames = frames;
    const mocapseg::Segmentation s = segmenter.finish();
    const mocapseg::TrialMetrics m = mocapseg::evaluate_trial(mocapseg::to_prediction(s), chained);
    INFO(frames << " frames, " << s.cuts.size() << " cuts predicted, " << chained.cuts.size() << " true; F1 at 0.5 s "
                << m.tolerant.f1 << " against " << separate.mean.tolerant.f1 << " for the parts");
    CHECK(frames >= 432000);
    CHECK(m.tolerant.f1 >= separate.mean.tolerant.f1 - 0.05);
    CHECK(m.accuracy >= separate.mean.accuracy - 0.05);
}

namespace {

// Frame accuracy of each development recording's behaviours (at least measured - 0.01, mean at least
// 0.90), then 13_29 and 14_14 as one batch: every exercise both subjects do gets one behaviour id, and
// the five get five ids. An exercise's id in a file is the id covering most of its true frames there.
void check_behaviours(const mocapseg::Options& options, const std::vector<double>& measured) {
    const mocapseg::TruthSet truth = development_truth();
    const std::vector<std::string> files = development_files();
    std::vector<mocapseg::Segmentation> results;
    double mean = 0;
    for (std::size_t i = 0; i < files.size(); ++i) {
        results.push_back(mocapseg::segment_file(files[i], options));
        const mocapseg::Segmentation& s = results.back();
        const double a = mocapseg::frame_accuracy(s.segments, truth.at(mocapseg::trial_name(files[i])).segments, s.frames);
        INFO(files[i] << ": frame accuracy from behaviours " << a);
        CHECK(a >= measured[i] - 0.01);
        mean += a / static_cast<double>(files.size());
    }
    CHECK(mean >= 0.90);
    mocapseg::group_behaviours({&results[2], &results[3]});
    const auto id_of = [&](const mocapseg::Segmentation& s, const std::string& trial, const std::string& exercise) {
        std::map<int, long> frames;
        for (const mocapseg::TruthSegment& t : truth.at(trial).segments)
            if (t.label == exercise)
                for (const mocapseg::Segment& p : s.segments)
                    frames[p.behaviour] += std::max(0L, std::min(p.end_frame, t.end_frame) - std::max(p.start_frame, t.start_frame) + 1);
        return std::max_element(frames.begin(), frames.end(), [](auto a, auto b) { return a.second < b.second; })->first;
    };
    std::set<int> ids;
    for (const std::string exercise : {"JumpJack", "Twist", "ArmCircle", "KneeRaise", "Squat"}) {
        const int a = id_of(results[2], "13_29", exercise), b = id_of(results[3], "14_14", exercise);
        INFO(exercise << ": B" << a << " in 13_29, B" << b << " in 14_14");
        CHECK(a == b);   // measured: all five, with either method's cuts
        ids.insert(a);
    }
    CHECK(ids.size() == 5);
}

}  // namespace

TEST_CASE("behaviours of the kernel method's segments: frame accuracy, and one name per exercise across two subjects") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    check_behaviours(mocapseg::Options{}, {0.952, 0.894, 0.972, 0.988});   // README, "Behaviours"
}

TEST_CASE("behaviours of the paper method's segments: frame accuracy, and one name per exercise across two subjects") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    check_behaviours(paper(), {0.961, 0.875, 0.927, 0.975});   // README, "Behaviours"
}

namespace {

// A derived set's summary (tests/derived_sets.hpp) with the default options.
derived::Summary derived_summary(const std::string& name, const std::vector<derived::Take>& takes) {
    derived::DerivedSet set{name, "", takes, true, {}};
    const std::vector<derived::CaseSet> cases = derived::prepare({set});
    return derived::summarize(cases.front(), derived::score(cases, mocapseg::Options{}).front());
}

// The same, checked against its measured mean A and F1 at 0.5 s less 0.01.
derived::Summary check_measured(const std::string& name, const std::vector<derived::Take>& takes, double accuracy, double f1) {
    const derived::Summary s = derived_summary(name, takes);
    INFO(name << ": A " << s.mean_accuracy << ", F1 " << s.mean_f1 << ", first/last found " << s.all_edge_found);
    CHECK(s.mean_accuracy >= accuracy - 0.01);
    CHECK(s.mean_f1 >= f1 - 0.01);
    return s;
}

}  // namespace

TEST_CASE("kernel method keeps the four development recordings' cuts at a quarter less and a quarter more penalty") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    // At 0.9375 s the search sets off 14_14's last 2.5 s (the subject stops twisting); the take-edge
    // stage joins them again, as they recur in the twist before them (README, "Choosing the defaults").
    for (const double penalty : {0.9375, 1.5625}) {
        INFO("penalty " << penalty);
        mocapseg::Options options;
        options.change_points.penalty = penalty;
        check_table(evaluate_files(development_files(), development_truth(), options),
                    {{"86_01", 0.9924, 1.0}, {"86_09", 0.9239, 0.889}, {"13_29", 0.9819, 1.0}, {"14_14", 0.9968, 1.0}},
                    {"mean", 0.9737, 0.972});
    }
}

TEST_CASE("kernel method on trimmed takes and shortened behaviours keeps its measured accuracy, with no false cut within 1 s of a splice") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const std::vector<derived::Take> four =
        derived::load_development(test_support::cmu_data(""), test_support::exercise_data(""));
    std::vector<derived::Take> trimmed_1, trimmed_15, shortened_15, shortened, controls;
    for (const derived::Take& t : four) {
        trimmed_1.push_back(derived::trimmed(t, 1.0));
        trimmed_15.push_back(derived::trimmed(t, 1.5));
        for (std::size_t s = 1; s + 1 < t.truth.segments.size(); ++s) {
            shortened_15.push_back(derived::shortened(t, s, 1.5));
            shortened.push_back(derived::shortened(t, s, 2.0));
        }
        controls.push_back(derived::spliced(t, derived::control_splices(t), t.name + " splice controls"));
    }
    // Measured with the defaults; only the take-edge stage's contrast and shortest piece and the
    // interruption stage's flank were chosen with the derived sets (leave-one-recording-out: README,
    // "Choosing the defaults").
    CHECK(check_measured("trimmed 1.5 s", trimmed_15, 0.954, 0.972).all_edge_found == 8);
    CHECK(check_measured("trimmed 1 s", trimmed_1, 0.938, 0.917).all_edge_found >= 7);
    // With the interruption stage, 86_01's jump and punch between two walks are found at 1.5 and 2 s.
    check_measured("shortened to 1.5 s", shortened_15, 0.954, 0.906);
    check_measured("shortened to 2 s", shortened, 0.951, 0.907);
    const derived::Summary c = derived_summary("splice controls", controls);
    CHECK(c.false_near_marks == 0);
}

TEST_CASE("kernel method on the four and their trimmed takes played at 0.8 and 1.25 times their speed keeps its measured accuracy") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const std::vector<derived::Take> four =
        derived::load_development(test_support::cmu_data(""), test_support::exercise_data(""));
    std::vector<derived::Take> slow, fast, trimmed_fast;
    for (const derived::Take& t : four) {
        slow.push_back(derived::retimed(t, 0.8));
        fast.push_back(derived::retimed(t, 1.25));
        trimmed_fast.push_back(derived::retimed(derived::trimmed(t, 1.5), 1.25));
    }
    // Measured with the defaults (make validate). At 0.8 the take-edge stage cuts off 13_29's last
    // 1.5 s, where the subject rises from the last squat and stops (README, "Choosing the defaults").
    check_measured("tempo 0.8", slow, 0.939, 0.904);
    check_measured("tempo 1.25", fast, 0.972, 0.972);
    CHECK(check_measured("trimmed 1.5 s at tempo 1.25", trimmed_fast, 0.941, 0.875).all_edge_found >= 7);
}
