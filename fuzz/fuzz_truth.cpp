// SPDX-License-Identifier: MIT
// Truth reader and evaluation: any bytes either read into well-formed truth or fail with
// mocapseg::Error; truth that reads is scored against cuts taken from the input's first bytes, and
// the scores must be in range (frame numbers up to LONG_MAX included: UBSan checks the arithmetic).
#include "fuzz_support.hpp"

#include <mocapseg/eval/metrics.hpp>
#include <mocapseg/eval/truth.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace {

void check_truth(const mocapseg::TrialTruth& t) {
    using fuzz::check;
    for (const mocapseg::TruthCut& cut : t.cuts)
        check(cut.first() >= 1 && cut.first() <= cut.most_likely && cut.most_likely <= cut.last(), "a cut outside [first, last]");
    long previous_end = 0;
    for (const mocapseg::TruthSegment& s : t.segments) {
        check(previous_end < s.start_frame && s.start_frame - 1 == previous_end && s.end_frame >= s.start_frame,
              "segments not contiguous from frame 1");
        previous_end = s.end_frame;
    }
    check(t.segments.empty() || t.frames == t.segments.back().end_frame, "frame count is not the last segment's end");
}

bool in_unit_range(double value) { return std::isnan(value) || (value >= 0.0 && value <= 1.0); }

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 4) return 0;
    // Bytes 0-3: the recording's length, three predicted cuts and the tolerance.
    const long frames = 1 + data[0] * 40;
    mocapseg::Prediction prediction;
    prediction.frames = frames;
    prediction.fps = 120.0;
    for (int c = 1; c <= 2; ++c) prediction.cuts.push_back(1 + data[c] * frames / 256);
    mocapseg::EvalOptions options;
    options.tolerance_s = data[3] == 255 ? INFINITY : data[3] / 50.0;
    fuzz::expect_only_mocapseg_errors([&] {
        std::istringstream in(std::string(reinterpret_cast<const char*>(data + 4), size - 4));
        const mocapseg::TruthSet truth = mocapseg::read_truth(in, "fuzz.tsv");
        for (const auto& [trial, t] : truth) {
            check_truth(t);
            mocapseg::TrialTruth scored = t;
            scored.frames = 0;          // the prediction's length is the recording's
            scored.segments.clear();
            const mocapseg::TrialMetrics m = mocapseg::evaluate_trial(prediction, scored, options);
            for (const mocapseg::CutScores* s : {&m.strict, &m.tolerant}) {
                fuzz::check(in_unit_range(s->precision) && in_unit_range(s->recall) && in_unit_range(s->f1),
                            "precision, recall or F1 outside [0, 1]");
                fuzz::check(s->hits >= 0 && s->hits <= std::min<long>(m.predicted_cuts, m.truth_cuts), "more hits than cuts");
            }
            fuzz::check(std::isnan(m.accuracy) || m.accuracy <= 1.0, "accuracy above 1");
            fuzz::check(std::isnan(m.false_alarm) || m.false_alarm >= 0.0, "a negative false-alarm term");
        }
    });
    return 0;
}
