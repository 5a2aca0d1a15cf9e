// SPDX-License-Identifier: MIT
#pragma once
// The segment command's output in --format json, csv, text, eaf or labels: each file's result, or in a
// batch the error that keeps a failed file's place, appended in input order.
//
//   cli::BatchOutput out("csv", /*several=*/true, parameters, /*timing=*/false, /*media=*/"");
//   out.add_result("a.amc", segmentation, nullptr);
//   out.add_error("b.amc", "b.amc:3: expected ...");
//   std::string csv = out.take();   // input,...,error rows; a batch's JSON is closed by finish()
#include <mocapseg/result.hpp>

#include <string>
#include <vector>

namespace cli {

class BatchOutput {
public:
    BatchOutput(std::string format, bool several, std::vector<mocapseg::Parameter> parameters, bool timing, std::string media);

    /// File `input`'s result (with its stage times when asked for --timing).
    void add_result(const std::string& input, const mocapseg::Segmentation& s, const mocapseg::StageTimes* times);
    /// File `input` failed: in a JSON or CSV batch an entry in its place; nothing otherwise.
    void add_error(const std::string& input, const std::string& error);
    /// Whether any result, or a batch's error entry, has been added: without one there is no output.
    bool placed_any() const { return placed_any_; }
    /// Closes a batch's JSON array (after the last file).
    void finish();
    /// What was formatted since the last take().
    std::string take();

private:
    std::string format_;
    bool several_;
    std::vector<mocapseg::Parameter> parameters_;
    bool timing_;
    std::string media_;
    std::string out_;
    bool placed_any_ = false;
};

}  // namespace cli
