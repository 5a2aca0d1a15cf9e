// SPDX-License-Identifier: MIT
#include "evaluation_output.hpp"

#include <mocapseg/detail/format.hpp>

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <type_traits>

namespace cli {
namespace {

// A metric in the table: `decimals` after the point and `unit`, or "-" when it could not be computed.
std::string number(double value, int decimals, const char* unit = "") {
    return std::isnan(value) ? "-" : mocapseg::detail::fixed(value, decimals) + unit;
}

// The fields of TrialMetrics or CutScores under their short names (the paper's A, a, e); a metric
// that could not be computed is null.
template <class Metrics>
nlohmann::ordered_json metrics_json(const Metrics& m) {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    Metrics::fields([&](auto member, const mocapseg::MetricField& field) {
        const auto& value = m.*member;
        using Value = std::decay_t<decltype(value)>;
        if constexpr (std::is_same_v<Value, mocapseg::CutScores>) j[field.short_name()] = metrics_json(value);
        else if constexpr (std::is_floating_point_v<Value>)
            j[field.short_name()] = std::isnan(value) ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(value);
        else j[field.short_name()] = value;
    });
    return j;
}

}  // namespace

std::string evaluation_table(const mocapseg::Evaluation& evaluation, double tolerance_s) {
    char header[256];
    std::snprintf(header, sizeof header, "%-8s %7s %9s %7s %7s %7s %6s %6s %9s %9s %8s %8s\n", "trial", "frames",
                  "cuts p/t", "A", "a", "e", "P", "R", "F1 0s", ("F1 " + mocapseg::detail::shortest(tolerance_s) + "s").c_str(),
                  "offset", "frameacc");
    std::string out = header;
    const auto row = [&](const std::string& name, const mocapseg::TrialMetrics& m) {
        char line[256];
        std::snprintf(line, sizeof line, "%-8s %7ld %9s %7s %7s %7s %6s %6s %9s %9s %8s %8s\n", name.c_str(), m.frames,
                      (std::to_string(m.predicted_cuts) + "/" + std::to_string(m.truth_cuts)).c_str(),
                      number(m.accuracy, 4).c_str(), number(m.false_alarm, 4).c_str(),
                      number(m.missed, 4).c_str(), number(m.tolerant.precision, 3).c_str(),
                      number(m.tolerant.recall, 3).c_str(), number(m.strict.f1, 3).c_str(),
                      number(m.tolerant.f1, 3).c_str(), number(m.tolerant.mean_offset_s, 2, "s").c_str(),
                      number(m.frame_accuracy, 3).c_str());
        out += line;
    };
    for (const auto& t : evaluation.trials) row(t.trial, t.metrics);
    if (evaluation.trials.size() > 1) row("mean", evaluation.mean);
    return out;
}

std::string evaluation_json(const mocapseg::Evaluation& evaluation, double tolerance_s) {
    nlohmann::ordered_json j;
    j["tolerance_s"] = tolerance_s;
    j["trials"] = nlohmann::ordered_json::array();
    for (const auto& t : evaluation.trials) {
        nlohmann::ordered_json row = metrics_json(t.metrics);
        row["trial"] = t.trial;
        j["trials"].push_back(row);
    }
    j["mean"] = metrics_json(evaluation.mean);
    // File names need not be UTF-8, JSON must be: such bytes become U+FFFD rather than an exception.
    return j.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace cli
