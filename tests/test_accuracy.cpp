// Guards the README's accuracy table: the default pipeline on the CMU trials 86_01 and 86_09 (and on
// the project's synthetic sample) against the human-marked cuts. The bounds are the measured values
// minus 0.01, so accuracy cannot silently regress.
#include "test_support.hpp"

#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/eval/truth.hpp>
#include <mocapseg/pipeline/segmenter.hpp>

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
    CHECK(e.mean.frame_accuracy >= 0.633 - 0.01);
}

TEST_CASE("default pipeline finds the synthetic sample's cuts") {
    const mocapseg::Evaluation e =
        evaluate_default({test_support::sample_data("sample.amc")}, mocapseg::read_truth(test_support::sample_data("sample_truth.tsv")));
    INFO("A " << e.mean.accuracy << ", F1 at 0.5 s " << e.mean.tolerant.f1);
    CHECK(e.mean.accuracy >= 0.9956 - 0.01);
    CHECK(e.mean.tolerant.f1 >= 1.0 - 0.01);
}
