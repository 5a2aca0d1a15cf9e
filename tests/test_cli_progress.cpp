// SPDX-License-Identifier: MIT
// mocapseg-cli's progress: on stderr only, plain lines when forced off a terminal, a status line
// redrawn in place on a terminal (stderr on a pseudo-terminal) for a batch and cleared at the end,
// nothing when not asked for off a terminal or when silenced, and the same stdout in every case.
#include "cli_run.hpp"
#include "test_support.hpp"

#include <regex>
#include <set>

namespace {

using Catch::Contains;
using cli_run::quoted;
using test_support::sample_data;

std::string four_samples() {
    const std::string sample = quoted(sample_data("sample.amc"));
    return sample + " " + sample + " " + sample + " " + sample;
}

std::vector<std::string> lines_of(const std::string& text) {
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

}  // namespace

TEST_CASE("option --progress off a terminal writes a plain line per file on stderr and leaves stdout alone") {
    const cli_run::Run quiet = cli_run::cli("-j 2 " + four_samples());
    REQUIRE(quiet.status == 0);
    CHECK(quiet.err.empty());   // off a terminal nothing is shown unless asked for

    const cli_run::Run shown = cli_run::cli("--progress -j 2 " + four_samples());
    REQUIRE(shown.status == 0);
    CHECK(shown.out == quiet.out);
    const std::vector<std::string> lines = lines_of(shown.err);
    const std::regex plain(R"(mocapseg-cli: ([0-4])/4 files, ([0-9,]+) frames(, [0-9,]+ frames/s)?(, [0-9:]+( left)?)?)");
    std::set<std::string> counts;
    for (const std::string& line : lines) {
        std::smatch m;
        REQUIRE(std::regex_match(line, m, plain));
        CHECK(line.find('\r') == std::string::npos);
        counts.insert(m[1]);
    }
    for (const char* n : {"1", "2", "3", "4"}) CHECK(counts.count(n) == 1);   // each file's end (and, if slow, lines between)
    CHECK_THAT(lines.back(), Contains("4/4 files, 14,400 frames"));   // four times the sample's 3,600
}

TEST_CASE("options --progress and --no-progress exclude each other") {
    const cli_run::Run both = cli_run::cli("--progress --no-progress " + quoted(sample_data("sample.amc")));
    CHECK(both.status == 2);
    CHECK_THAT(both.err, Contains("--progress") && Contains("excludes"));
}

TEST_CASE("on a terminal a batch shows one status line, redrawn in place and cleared at the end") {
    const std::string sample = sample_data("sample.amc");
    const cli_run::Run shown = cli_run::run_cli_on_terminal({"-j", "1", sample, sample, sample, sample});
    REQUIRE(shown.status == 0);
    CHECK_THAT(shown.err, Contains("\r\033[Kmocapseg-cli: ") && Contains("/4 files, "));
    CHECK(shown.err.find('\n') == std::string::npos);   // redrawn, never scrolled
    CHECK(shown.err.size() >= 3);
    CHECK(shown.err.substr(shown.err.size() - 4) == "\r\033[K");   // the terminal left as it was
    CHECK(shown.out == cli_run::cli("-j 1 " + four_samples()).out);

    const cli_run::Run silenced = cli_run::run_cli_on_terminal({"--no-progress", sample, sample});
    REQUIRE(silenced.status == 0);
    CHECK(silenced.err.empty());
    const cli_run::Run short_work = cli_run::run_cli_on_terminal({sample});   // one file of 30 s: not long work
    REQUIRE(short_work.status == 0);
    CHECK(short_work.err.empty());
}
