// SPDX-License-Identifier: MIT
#pragma once
// What `mocapseg-cli eval` scores: predictions read from result files (mocapseg-cli's JSON, JSON
// with only "cuts", e.g. from ruptures, or text lists of cut frames), one per trial.
//
//   cli::Predictions predictions;
//   cli::Origins origins;
//   std::vector<std::string> failures;
//   cli::read_results("batch.json", predictions, origins, failures, {0, 120.0});
#include "commands.hpp"

#include <mocapseg/eval/metrics.hpp>

#include <map>
#include <string>
#include <vector>

namespace cli {

using Predictions = std::map<std::string, mocapseg::Prediction>;

// Where each trial's prediction came from, so that a second one for the same trial is refused rather
// than replacing the first without a word.
class Origins {
public:
    /// Throws UsageError if `trial` already has a prediction.
    void add(const std::string& trial, const std::string& where) {
        const auto [known, added] = origins_.emplace(trial, where);
        if (!added)
            throw UsageError("two predictions for trial '" + trial + "': " + known->second + " and " + where +
                             "; evaluate them in separate runs");
    }

private:
    std::map<std::string, std::string> origins_;
};

// What eval assumes of results that do not say: --frames (0: the truth's count) and --fps.
struct ResultDefaults {
    long frames = 0;
    double fps = 120.0;
};

// Reads a file of predicted cuts: a mocapseg-cli result (one JSON object or an array of them), JSON
// with only "cuts" (e.g. from ruptures), or a text list of cut frames. A result's trial is the name of
// its "input", else the file's name. A batch's entry for a file that failed ({"input", "error"}) is
// added to `failures` as "WHERE: INPUT failed: ERROR".
void read_results(const std::string& file, Predictions& predictions, Origins& origins, std::vector<std::string>& failures,
                  const ResultDefaults& defaults);

}  // namespace cli
