// Guards the README's accuracy table: the default pipeline on the CMU trials 86_01 and 86_09 (and on
// the project's synthetic sample) against the human-marked cuts, and the behaviours on all four
// development recordings against the human labels. The bounds are the measured values
// minus 0.01, so accuracy cannot silently regress.
#include "test_support.hpp"

#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

#include <algorithm>
#include <filesystem>
#include <map>
#include <set>

namespace {

mocapseg::Evaluation evaluate_default(const std::vector<std::string>& motions, const mocapseg::TruthSet& truth) {
    std::map<std::string, mocapseg::Prediction> predictions;
    for (const std::string& motion : motions)
        predictions[mocapseg::trial_name(motion)] = mocapseg::to_prediction(mocapseg::segment_file(motion, mocapseg::Options{}));
    return mocapseg::evaluate(predictions, truth);
}

}  // namespace

TEST_CASE("default pipeline on CMU 86_01 + 86_09 keeps its measured accuracy") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const mocapseg::TruthSet truth = mocapseg::merge_truth(mocapseg::read_truth(test_support::cmu_data("truth/barbic2004.tsv")),
                                                           mocapseg::read_truth(test_support::cmu_data("truth/aca_labels.tsv")));
    const mocapseg::Evaluation e =
        evaluate_default({test_support::cmu_data("86_01.amc"), test_support::cmu_data("86_09.amc")}, truth);
    INFO("mean A " << e.mean.accuracy << ", F1 at 0.5 s " << e.mean.tolerant.f1 << ", frame accuracy " << e.mean.frame_accuracy);
    CHECK(e.mean.accuracy >= 0.9614 - 0.01);
    CHECK(e.mean.tolerant.f1 >= 0.944 - 0.01);
    CHECK(e.mean.frame_accuracy >= 0.918 - 0.01);   // from behaviour ids (0.633 from k-means labels)
}

TEST_CASE("behaviours: frame accuracy on the four development recordings, and one name per exercise across two subjects") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    if (!std::filesystem::exists(test_support::exercise_data("13_29.amc"))) {
        WARN("skipped: CMU exercise data not found at " << test_support::exercise_data(""));
        return;
    }
    mocapseg::TruthSet truth = mocapseg::read_truth(test_support::cmu_data("truth/aca_labels.tsv"));
    truth = mocapseg::merge_truth(truth, mocapseg::read_truth(test_support::exercise_data("truth/fox2014_labels.tsv")));
    // Measured (README, "Behaviours"): 0.961, 0.875, 0.927, 0.975; the cuts bound them (one truth cut
    // missed in 86_09's look_around and 13_29's ToeTouch, see the accuracy table).
    const std::vector<std::pair<std::string, double>> measured = {{test_support::cmu_data("86_01.amc"), 0.961},
                                                                  {test_support::cmu_data("86_09.amc"), 0.875},
                                                                  {test_support::exercise_data("13_29.amc"), 0.927},
                                                                  {test_support::exercise_data("14_14.amc"), 0.975}};
    std::vector<mocapseg::Segmentation> results;
    double mean = 0;
    for (const auto& [motion, accuracy] : measured) {
        results.push_back(mocapseg::segment_file(motion, mocapseg::Options{}));
        const mocapseg::Segmentation& s = results.back();
        const double a = mocapseg::frame_accuracy(s.segments, truth.at(mocapseg::trial_name(motion)).segments, s.frames);
        INFO(motion << ": frame accuracy " << a);
        CHECK(a >= accuracy - 0.01);
        mean += a / 4;
    }
    CHECK(mean >= 0.90);

    // 13_29 and 14_14 as one batch: every exercise both subjects do gets one behaviour id. An
    // exercise's id in a file is the id covering most of its true frames there.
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
    int shared = 0;
    for (const std::string exercise : {"JumpJack", "Twist", "ArmCircle", "KneeRaise", "Squat"}) {
        const int a = id_of(results[2], "13_29", exercise), b = id_of(results[3], "14_14", exercise);
        INFO(exercise << ": B" << a << " in 13_29, B" << b << " in 14_14");
        CHECK(a == b);   // measured: all five
        shared += a == b;
        ids.insert(a);
    }
    CHECK(shared >= 4);
    CHECK(ids.size() == 5);   // and five different ids: no two exercises named alike
}

TEST_CASE("default pipeline finds the synthetic sample's cuts") {
    const mocapseg::Evaluation e =
        evaluate_default({test_support::sample_data("sample.amc")}, mocapseg::read_truth(test_support::sample_data("sample_truth.tsv")));
    INFO("A " << e.mean.accuracy << ", F1 at 0.5 s " << e.mean.tolerant.f1);
    CHECK(e.mean.accuracy >= 0.9956 - 0.01);
    CHECK(e.mean.tolerant.f1 >= 1.0 - 0.01);
}
