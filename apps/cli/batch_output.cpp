// SPDX-License-Identifier: MIT
#include "batch_output.hpp"

#include <mocapseg/outputs/formats.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <sstream>
#include <utility>

namespace cli {

namespace {

// `field` quoted as RFC 4180 quotes a CSV field: its quotes doubled.
std::string csv_quoted(const std::string& field) {
    std::string quoted = "\"";
    for (const char c : field) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    return quoted + "\"";
}

// `field` as one CSV field: quoted when it holds a comma, a quote or a line break; as it is otherwise.
std::string csv_field(const std::string& field) {
    return field.find_first_of(",\"\r\n") == std::string::npos ? field : csv_quoted(field);
}

// A batch's CSV: each file's rows after an input column, and an error column, empty but for the one
// row that keeps a failed file's place.
std::string with_input_column(const std::string& csv, const std::string& input, bool header) {
    std::stringstream in(csv);
    std::string out;
    std::string line;
    std::getline(in, line);
    if (header) out += "input," + line + ",error\n";
    const std::string field = csv_field(input);
    while (std::getline(in, line)) out += field + "," + line + ",\n";
    return out;
}

std::string csv_error_row(const std::string& input, const std::string& error, bool header) {
    const std::string csv = mocapseg::to_csv(mocapseg::Segmentation{});
    const std::string columns = csv.substr(0, csv.find('\n'));   // the columns of a result's rows
    return (header ? "input," + columns + ",error\n" : "") + csv_field(input) + "," +
           std::string(static_cast<std::size_t>(std::count(columns.begin(), columns.end(), ',') + 1), ',') +
           csv_quoted(error) + "\n";
}

// A batch's JSON entry for a file that failed, in its place: {"input": ..., "error": ...}.
std::string json_error(const std::string& input, const std::string& error) {
    const nlohmann::ordered_json entry{{"input", input}, {"error", error}};
    return entry.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace

BatchOutput::BatchOutput(std::string format, bool several, std::vector<mocapseg::Parameter> parameters, bool timing,
                         std::string media)
    : format_(std::move(format)), several_(several), parameters_(std::move(parameters)), timing_(timing), media_(std::move(media)) {}

void BatchOutput::add_result(const std::string& input, const mocapseg::Segmentation& s, const mocapseg::StageTimes* times) {
    if (format_ == "json") {
        if (several_) out_ += placed_any_ ? ",\n" : "[\n";
        out_ += mocapseg::to_json(s, parameters_, input, timing_ ? times : nullptr);
    } else if (format_ == "csv") {
        out_ += several_ ? with_input_column(mocapseg::to_csv(s), input, !placed_any_) : mocapseg::to_csv(s);
    } else if (format_ == "eaf") {
        out_ += mocapseg::to_eaf(s, media_);   // no --media: no media link (a motion file is none)
    } else if (format_ == "labels") {
        out_ += mocapseg::to_labels(s);
    } else {
        out_ += mocapseg::to_text(s, input);
    }
    placed_any_ = true;
}

void BatchOutput::add_error(const std::string& input, const std::string& error) {
    if (!several_) return;
    if (format_ == "json") out_ += (placed_any_ ? ",\n" : "[\n") + json_error(input, error);
    if (format_ == "csv") out_ += csv_error_row(input, error, !placed_any_);
    placed_any_ = placed_any_ || format_ == "json" || format_ == "csv";
}

void BatchOutput::finish() {
    if (format_ == "json" && several_ && placed_any_) out_ += "]\n";
}

std::string BatchOutput::take() { return std::exchange(out_, std::string()); }

}  // namespace cli
