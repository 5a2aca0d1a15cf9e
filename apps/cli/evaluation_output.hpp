// SPDX-License-Identifier: MIT
#pragma once
// The output of `mocapseg-cli eval`: a table (one row per trial, and their mean) or JSON with the
// metrics under their short names (the paper's A, a, e), null where one could not be computed.
//
//   std::cout << cli::evaluation_table(mocapseg::evaluate(predictions, truth, {0.5}), 0.5);
#include <mocapseg/eval/metrics.hpp>

#include <string>

namespace cli {

std::string evaluation_table(const mocapseg::Evaluation& evaluation, double tolerance_s);
std::string evaluation_json(const mocapseg::Evaluation& evaluation, double tolerance_s);

}  // namespace cli
