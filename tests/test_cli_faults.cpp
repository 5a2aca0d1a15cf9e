// SPDX-License-Identifier: MIT
// mocapseg-cli when the world misbehaves: unreadable inputs, directories, outputs that cannot be
// written (missing or read-only folders, /dev/full), runs stopped by a signal, batches that mix good
// and bad files, bytes that are not UTF-8, and a 2 GB file of zeros. Every failure is exit 1 and one
// clean line naming the file; no output is ever partial. The CLI runs as a child process (fork/exec,
// no shell), so that the tests can signal it and read its exit status, time and memory use.
#include "cli_run.hpp"
#include "test_support.hpp"

#include "../fuzz/invariants.hpp"

#include <mocapseg/io/amc.hpp>
#include <mocapseg/io/asf.hpp>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using cli_run::Child;
using cli_run::Clock;
using cli_run::ended;
using cli_run::Run;
using cli_run::run_cli;
using cli_run::scratch;
using cli_run::scratch_root;
using cli_run::start_cli;
using cli_run::start_cli_on_pipe;
using cli_run::wait_for;
using test_support::read_text;

void spit(const fs::path& path, const std::string& content) { std::ofstream(path, std::ios::binary) << content; }

long lines(const std::string& text) { return static_cast<long>(std::count(text.begin(), text.end(), '\n')); }

std::string sample_amc() { return test_support::sample_data("sample.amc"); }
std::string sample_asf() { return test_support::sample_data("sample.asf"); }

bool running_as_root() { return ::geteuid() == 0; }

// One frame of the sample skeleton's AMC, followed by `extra` as line 4.
std::string amc_with_line_4(const std::string& extra) {
    return ":FULLY-SPECIFIED\n:DEGREES\n1\n" + extra + "\nroot 0 0 0 0 0 0\n";
}

// Hidden files in `folder`: the temporary files of unfinished outputs.
std::vector<std::string> hidden_files(const fs::path& folder) {
    std::vector<std::string> hidden;
    std::error_code ignored;
    for (const auto& entry : fs::directory_iterator(folder, ignored))
        if (entry.path().filename().string().front() == '.') hidden.push_back(entry.path().filename().string());
    return hidden;
}

// A recording that takes the CLI several seconds: the sample, `copies` times over.
std::vector<std::string> long_batch(int copies) {
    std::vector<std::string> args{"-j", "1", "--asf", sample_asf()};
    for (int i = 0; i < copies; ++i) args.push_back(sample_amc());
    return args;
}

// `count` symlinks to the sample in `dir` with distinct trial names, so that their pieces do not collide.
std::vector<std::string> linked_samples(const fs::path& dir, int count) {
    std::vector<std::string> inputs;
    for (int i = 1; i <= count; ++i) {
        const fs::path link = dir / ("take" + std::to_string(i) + ".amc");
        fs::create_symlink(sample_amc(), link);
        inputs.push_back(link.string());
    }
    return inputs;
}

// Sends `signal` once a temporary piece exists in `pieces`, i.e. while the CLI writes its outputs;
// false if the CLI ended before one was seen.
bool signal_while_writing(const Child& child, const fs::path& pieces, int signal) {
    while (!ended(child)) {
        if (fs::is_directory(pieces) && !hidden_files(pieces).empty()) return ::kill(child.pid, signal) == 0;
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return false;
}

}  // namespace

TEST_CASE("an input that cannot be read is one clean error") {
    const fs::path dir = scratch("unreadable");
    // Reading /proc/self/mem at offset 0 fails with EIO for everyone, root included.
    const fs::path mem = dir / "mem.amc";
    fs::create_symlink("/proc/self/mem", mem);
    const Run eio = run_cli({"--asf", sample_asf(), mem.string()});
    CHECK(eio.status == 1);
    CHECK(lines(eio.err) == 1);
    CHECK(eio.err.find(mem.string() + ":1: cannot read AMC file: Input/output error") != std::string::npos);
    CHECK(eio.out.empty());

    const fs::path locked = dir / "locked.amc";
    fs::copy_file(sample_amc(), locked);
    fs::permissions(locked, fs::perms::none);
    if (running_as_root()) {
        WARN("running as root, which reads files despite chmod 000: the permission case is skipped "
             "(the unreadable /proc/self/mem case above still ran)");
        return;
    }
    const Run denied = run_cli({"--asf", sample_asf(), locked.string()});
    CHECK(denied.status == 1);
    CHECK(lines(denied.err) == 1);
    CHECK(denied.err.find(locked.string() + ": cannot open AMC file: Permission denied") != std::string::npos);
}

TEST_CASE("a directory as input is one clean error") {
    const fs::path dir = scratch("directories");
    fs::create_directories(dir / "take.amc");
    fs::create_directories(dir / "take.bvh");
    fs::create_directories(dir / "take");
    const Run amc = run_cli({"--asf", sample_asf(), (dir / "take.amc").string()});
    CHECK(amc.status == 1);
    CHECK(lines(amc.err) == 1);
    CHECK(amc.err.find((dir / "take.amc").string() + ": cannot read AMC file: it is a directory") != std::string::npos);
    const Run bvh = run_cli({(dir / "take.bvh").string()});
    CHECK(bvh.status == 1);
    CHECK(lines(bvh.err) == 1);
    CHECK(bvh.err.find((dir / "take.bvh").string() + ": cannot read file: it is a directory") != std::string::npos);
    const Run plain = run_cli({(dir / "take").string()});
    CHECK(plain.status == 1);
    CHECK(plain.err.find("unknown motion file type") != std::string::npos);
    for (const Run* r : {&amc, &bvh, &plain}) CHECK(r->out.empty());
}

TEST_CASE("output (-o) into a missing, read-only or non-file target fails without writing") {
    const fs::path dir = scratch("targets");
    const fs::path missing = dir / "no-such-folder" / "result.json";
    const Run r = run_cli({"-o", missing.string(), sample_amc()});
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find(missing.string() + ": cannot write output: folder " + missing.parent_path().string() +
                     ": No such file or directory") != std::string::npos);
    CHECK_FALSE(fs::exists(missing.parent_path()));

    const Run folder = run_cli({"-o", dir.string(), sample_amc()});
    CHECK(folder.status == 1);
    CHECK(folder.err.find(dir.string() + ": is a directory") != std::string::npos);

    // /proc takes no new files, whoever asks.
    const Run proc = run_cli({"-o", "/proc/mocapseg-result.json", sample_amc()});
    CHECK(proc.status == 1);
    CHECK(lines(proc.err) == 1);
    CHECK(proc.err.find("/proc/mocapseg-result.json: cannot create output file") != std::string::npos);
    CHECK_FALSE(fs::exists("/proc/mocapseg-result.json"));

    const fs::path read_only = dir / "read-only";
    fs::create_directories(read_only);
    fs::permissions(read_only, fs::perms::owner_read | fs::perms::owner_exec);
    if (running_as_root()) {
        WARN("running as root, which writes into chmod 555 folders: the read-only folder case is skipped "
             "(the /proc case above still ran)");
    } else {
        const Run denied = run_cli({"-o", (read_only / "result.json").string(), sample_amc()});
        CHECK(denied.status == 1);
        CHECK(denied.err.find("result.json: cannot write output: folder " + read_only.string() + ": Permission denied") !=
              std::string::npos);
        CHECK(fs::is_empty(read_only));
    }
    fs::permissions(read_only, fs::perms::owner_all);
}

TEST_CASE("output (-o) to /dev/full fails with a message and leaves /dev/full a device") {
    if (!fs::is_character_file("/dev/full")) {
        WARN("skipped: no /dev/full on this system");
        return;
    }
    const Run r = run_cli({"-o", "/dev/full", sample_amc()});
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find("/dev/full: cannot write output: No space left on device") != std::string::npos);
    CHECK(r.out.empty());
    CHECK(fs::is_character_file("/dev/full"));  // written through, never replaced by a rename
}

TEST_CASE("a run stopped by a signal leaves the target as it was and no temporary file") {
    const fs::path dir = scratch("stopped");
    const fs::path target = dir / "result.json";
    for (const int signal : {SIGTERM, SIGINT, SIGKILL}) {
        INFO("signal " << signal);
        spit(target, "previous result\n");
        std::vector<std::string> args = long_batch(200);
        args.insert(args.begin(), {"-o", target.string()});
        const Child child = start_cli(args);
        std::this_thread::sleep_for(std::chrono::milliseconds(300));
        REQUIRE(::kill(child.pid, signal) == 0);
        const Run r = wait_for(child);
        CHECK(r.signal == signal);
        CHECK(read_text(target) == "previous result\n");
        CHECK(hidden_files(dir).empty());
    }
}

TEST_CASE("a --split run stopped while writing pieces: SIGTERM removes the temporary pieces") {
    const fs::path dir = scratch("split-stopped");
    const std::vector<std::string> inputs = linked_samples(dir, 12);
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(sample_asf());
    for (const int signal : {SIGTERM, SIGKILL}) {
        INFO("signal " << signal);
        const fs::path pieces = dir / ("pieces-" + std::to_string(signal));
        std::vector<std::string> args{"-j", "1", "--asf", sample_asf(), "--split", pieces.string(), "-o",
                                      (dir / "result.json").string()};
        args.insert(args.end(), inputs.begin(), inputs.end());
        const Child child = start_cli(args);
        const bool sent = signal_while_writing(child, pieces, signal);
        const Run r = wait_for(child);
        // The signal is sent once a temporary piece is seen, but the CLI may finish every piece
        // before it arrives (kill() of a process that has just exited succeeds too): then the run
        // is whole and exits 0. (That a signal does end a run is checked above, on a longer one.)
        const bool interrupted = sent && r.signal != 0;
        if (interrupted) {
            CHECK(r.signal == signal);
        } else {
            CHECK(r.status == 0);
            WARN("the CLI finished before the signal arrived; nothing was interrupted");
        }
        if (signal == SIGKILL && interrupted) {
            // SIGKILL cannot be caught: temporary pieces may stay, hidden, but never under a piece's name.
            WARN(hidden_files(pieces).size() << " hidden temporary piece(s) left after SIGKILL, as expected");
        } else {
            CHECK(hidden_files(pieces).empty());
        }
        // Every visible file is whole, whichever step the signal stopped: the pieces and, once the
        // renames have begun, the skeleton copies beside them.
        for (const auto& entry : fs::directory_iterator(pieces)) {
            const fs::path file = entry.path();
            if (file.filename().string().front() == '.') continue;
            INFO(file.string());
            if (file.extension() == ".asf") CHECK(read_text(file) == read_text(sample_asf()));
            else CHECK_NOTHROW(mocapseg::read_amc(file.string(), skeleton));
        }
    }
}

TEST_CASE("a run stopped while it copies standard input: SIGTERM removes the copy and its folder") {
    // The CLI's temporary folder goes to TMPDIR, here a folder of the test's own; standard input is a
    // pipe that this test keeps open after a first frame, so the CLI is still copying it.
    const fs::path tmp = scratch("stdin-stopped");
    const auto [child, input] = start_cli_on_pipe({"--input-format", "amc", "--asf", sample_asf(), "-"}, tmp);
    const std::string first = ":FULLY-SPECIFIED\n:DEGREES\n1\n";
    REQUIRE(::write(input, first.data(), first.size()) == static_cast<ssize_t>(first.size()));
    // Wait (at most 20 s) until the copy exists, then stop the run.
    bool copying = false;
    for (const Clock::time_point until = Clock::now() + std::chrono::seconds(20); !copying && Clock::now() < until;) {
        std::error_code ignored;
        for (const auto& entry : fs::directory_iterator(tmp, ignored))
            copying = copying || (entry.path().filename().string().rfind("mocapseg-stdin-", 0) == 0 &&
                                  fs::exists(entry.path() / "stdin.amc", ignored));
        if (!copying) std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    CHECK(copying);
    ::kill(child.pid, SIGTERM);
    const Run r = wait_for(child);
    ::close(input);
    CHECK(r.signal == SIGTERM);
    CHECK(fs::is_empty(tmp));
}

TEST_CASE("binary standard input is refused at its first NUL, not copied to the end") {
    // Two header lines, then zeros through a pipe, up to 1 GiB (as `cat /dev/zero | mocapseg-cli -`
    // would, forever): the CLI must stop reading at once, so the writer soon finds the pipe closed.
    const fs::path tmp = scratch("stdin-binary");
    const auto [child, input] = start_cli_on_pipe({"--input-format", "amc", "--asf", sample_asf(), "-"}, tmp);
    const auto previous = std::signal(SIGPIPE, SIG_IGN);   // a closed pipe is then EPIPE, not death
    std::string block = ":FULLY-SPECIFIED\n:DEGREES\n";
    std::size_t written = 0;
    for (; written < (std::size_t{1} << 30); block.assign(std::size_t{1} << 20, '\0')) {
        const ssize_t n = ::write(input, block.data(), block.size());
        if (n <= 0) break;
        written += static_cast<std::size_t>(n);
    }
    ::close(input);
    std::signal(SIGPIPE, previous);
    const Run r = wait_for(child);
    CHECK(written < (std::size_t{64} << 20));
    CHECK(r.status == 1);
    CHECK(r.err == "mocapseg-cli: <stdin>:3: expected text, found a NUL byte (binary data?)\n");
    CHECK(r.out.empty());
    CHECK(fs::is_empty(tmp));
}

TEST_CASE("a batch of good and bad files: the good ones give results, exit 1, one line per bad one") {
    const fs::path dir = scratch("batch");
    const fs::path good = dir / "good.amc";
    fs::copy_file(sample_amc(), good);
    const fs::path missing = dir / "missing.amc";
    const fs::path folder = dir / "folder.amc";
    fs::create_directories(folder);
    const fs::path nul = dir / "nul.amc";
    spit(nul, amc_with_line_4(std::string("lfemur 1 2\0 3", 13)));
    const fs::path truncated = dir / "truncated.amc";
    spit(truncated, ":FULLY-SPECIFIED\n:DEGREES\n");
    const Run r = run_cli({"--asf", sample_asf(), sample_amc(), missing.string(), folder.string(), nul.string(),
                       truncated.string(), good.string()});
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 4);
    CHECK(invariants::clean_text(r.err));
    CHECK(r.err.find(missing.string() + ": cannot open AMC file: No such file or directory") != std::string::npos);
    CHECK(r.err.find(folder.string() + ": cannot read AMC file: it is a directory") != std::string::npos);
    CHECK(r.err.find(nul.string() + ":4: expected text, found a NUL byte") != std::string::npos);
    CHECK(r.err.find(truncated.string() + ":2: end of file before the first frame") != std::string::npos);
    const auto results = nlohmann::json::parse(r.out);
    REQUIRE(results.is_array());
    REQUIRE(results.size() == 6);   // every file in its place, the bad ones as {"input", "error"}
    CHECK(results[0].at("input") == sample_amc());
    CHECK(results[5].at("input") == good.string());
    CHECK(results[0].at("cuts") == results[5].at("cuts"));
    const fs::path bad[] = {missing, folder, nul, truncated};
    for (int i = 0; i < 4; ++i) {
        CHECK(results[i + 1].size() == 2);
        CHECK(results[i + 1].at("input") == bad[i].string());
        CHECK(r.err.find("mocapseg-cli: " + results[i + 1].at("error").get<std::string>() + "\n") != std::string::npos);
    }
}

TEST_CASE("bytes that are not UTF-8 give clean one-line errors, and clean JSON for file names") {
    const fs::path dir = scratch("utf8");
    const fs::path amc = dir / "bone.amc";
    spit(amc, amc_with_line_4("\xFF\xFE\x1B[31mbone 1 2 3"));
    const Run bone = run_cli({"--asf", sample_asf(), amc.string()});
    CHECK(bone.status == 1);
    CHECK(lines(bone.err) == 1);
    CHECK(invariants::clean_text(bone.err));
    CHECK(bone.err.find(amc.string() + ":4: expected a bone of the skeleton, found unknown bone '\\xFF\\xFE\\x1B[31mbone'") !=
          std::string::npos);

    // A skeleton whose hierarchy names a bone in Latin-1 ("f\xE9mur"), which :bonedata spells in UTF-8.
    const fs::path asf = dir / "latin1.asf";
    spit(asf, ":bonedata\nbegin\nname f\xC3\xA9mur\nend\n:hierarchy\nbegin\nroot f\xE9mur\nend\n");
    const Run skeleton = run_cli({"--asf", asf.string(), sample_amc()});
    CHECK(skeleton.status == 1);
    CHECK(lines(skeleton.err) == 1);
    CHECK(invariants::clean_text(skeleton.err));
    CHECK(skeleton.err.find(asf.string() + ":7: expected a bone of :bonedata in the hierarchy, found 'f\\xE9mur'") !=
          std::string::npos);

    // A file name that is not UTF-8 still gives a JSON document (the byte becomes U+FFFD), not an abort.
    const fs::path latin1_name = dir / "caf\xE9.amc";
    fs::copy_file(sample_amc(), latin1_name);
    const Run named = run_cli({"--asf", sample_asf(), latin1_name.string()});
    CHECK(named.status == 0);
    CHECK(named.err.empty());
    REQUIRE(invariants::clean_text(named.out));
    CHECK(nlohmann::json::parse(named.out).at("input") == (dir / "caf\xEF\xBF\xBD.amc").string());
}

TEST_CASE("a 2 GB sparse file of zeros is rejected at once, in bounded memory") {
    const fs::path dir = scratch("zeros");
    constexpr std::uintmax_t two_gb = std::uintmax_t{2} << 30;
    for (const std::string name : {"x.amc", "x.bvh", "x.asf"}) {
        const fs::path zeros = dir / name;
        {
            std::ofstream create(zeros);
        }
        fs::resize_file(zeros, two_gb);  // truncate(2): sparse, so it costs no disk space
        REQUIRE(fs::file_size(zeros) == two_gb);
        // --asf only with AMC input: with a BVH it would be a usage error.
        const std::vector<std::string> args = name == "x.asf"   ? std::vector<std::string>{"--asf", zeros.string(), sample_amc()}
                                              : name == "x.amc" ? std::vector<std::string>{"--asf", sample_asf(), zeros.string()}
                                                                : std::vector<std::string>{zeros.string()};
        const Run r = run_cli(args);
        INFO(name << ": " << r.err << " in " << r.seconds << " s, " << r.max_rss_kb << " kB");
        CHECK(r.status == 1);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(zeros.string() + ":1: expected text, found a NUL byte") != std::string::npos);
        CHECK(r.seconds < 2.0);
        CHECK(r.max_rss_kb < 256 * 1024);
        fs::remove(zeros);
    }
}

// ---------------------------------------------------------------------------------------------
// Issue 13: nothing lost, nothing partial.

namespace {

// Every file in `folder`, hidden ones included.
std::vector<std::string> all_files(const fs::path& folder) {
    std::vector<std::string> names;
    std::error_code ignored;
    for (const auto& entry : fs::directory_iterator(folder, ignored)) names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// Runs the CLI, killing it after `seconds` (a run that would block reading a pipe).
Run cli_within(const std::vector<std::string>& args, double seconds) {
    const Child child = start_cli(args);
    const auto deadline = Clock::now() + std::chrono::duration<double>(seconds);
    while (!ended(child) && Clock::now() < deadline) std::this_thread::sleep_for(std::chrono::milliseconds(5));
    if (!ended(child)) ::kill(child.pid, SIGKILL);
    return wait_for(child);
}

// A copy of the sample recording and its skeleton in `dir`.
fs::path copy_sample(const fs::path& dir) {
    fs::copy_file(sample_asf(), dir / "sample.asf");
    fs::copy_file(sample_amc(), dir / "sample.amc");
    return dir / "sample.amc";
}

}  // namespace

TEST_CASE("an output that resolves to an input or to another output is refused before reading") {
    const fs::path dir = scratch("overwrite-input");
    const fs::path input = copy_sample(dir);
    const std::string original = read_text(input);
    fs::create_symlink(input, dir / "link.json");
    fs::create_hard_link(input, dir / "hard.json");
    const fs::path not_yet = dir / "new.json";
    struct Case {
        std::vector<std::string> args;
        std::string message;
    };
    const std::vector<Case> cases{
        {{"-o", input.string(), input.string()}, input.string() + ": is also an input (" + input.string() + ")"},
        {{"--report", (dir / "sample.asf").string(), input.string()}, (dir / "sample.asf").string() + ": is also an input"},
        {{"-o", (dir / "link.json").string(), input.string()}, (dir / "link.json").string() + ": is also an input"},
        {{"-o", (dir / "hard.json").string(), input.string()}, (dir / "hard.json").string() + ": is also an input"},
        {{"-o", (dir / "." / "sample.amc").string(), input.string()}, "is also an input"},
        // Two outputs that are one file, the file not existing yet (realpath), or named two ways.
        {{"--report", not_yet.string(), "-o", not_yet.string(), input.string()}, not_yet.string() + ": would be written twice"},
        {{"--report", not_yet.string(), "-o", (dir / ".." / dir.filename() / "new.json").string(), input.string()},
         "would be written twice"},
        // eval -o onto its truth file.
        {{"eval", "--truth", test_support::sample_data("sample_truth.tsv"), "-o",
          test_support::sample_data("sample_truth.tsv"), input.string()},
         "sample_truth.tsv: is also an input"},
    };
    for (const Case& c : cases) {
        INFO(c.args[1]);
        const Run r = run_cli(c.args);
        CHECK(r.status == 1);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find(c.message) != std::string::npos);
        CHECK(r.out.empty());
    }
    // Refused before reading: a pipe nobody writes to would block the first read.
    const fs::path fifo = dir / "pipe.amc";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const Run piped = cli_within({"--asf", (dir / "sample.asf").string(), "-o", fifo.string(), fifo.string()}, 5.0);
    CHECK(piped.signal == 0);
    CHECK(piped.status == 1);
    CHECK(piped.err.find(fifo.string() + ": is also an input") != std::string::npos);
    fs::remove(fifo);
    CHECK(read_text(input) == original);
    CHECK(fs::is_symlink(dir / "link.json"));
    CHECK_FALSE(fs::exists(not_yet));
    CHECK(all_files(dir) == std::vector<std::string>{"hard.json", "link.json", "sample.amc", "sample.asf"});
}

TEST_CASE("a failing run leaves no output behind, whatever fails") {
    const fs::path dir = scratch("all-or-nothing");
    const fs::path input = copy_sample(dir);
    const fs::path pieces = dir / "pieces";
    // A missing folder for one output: refused before the work, no piece, no other output.
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{"--split", pieces.string(), "--report", "/nonexistent/r.svg", input.string()},
          std::vector<std::string>{"--split", pieces.string(), "-o", "/nonexistent/o.json", input.string()},
          std::vector<std::string>{"--report", (dir / "r.svg").string(), "-o", "/nonexistent/o.json", input.string()}}) {
        const Run r = run_cli(args);
        CHECK(r.status == 1);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.find("/nonexistent/") != std::string::npos);
        CHECK(r.err.find("cannot write output: folder /nonexistent: No such file or directory") != std::string::npos);
        CHECK(r.seconds < 0.5 * test_support::sanitizer_slowdown);
        CHECK(all_files(dir) == std::vector<std::string>{"sample.amc", "sample.asf"});
    }
    // Before the work: with a pipe as input, nothing is opened (the first read would block).
    const fs::path fifo = dir / "pipe.amc";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const Run piped = cli_within({"--asf", (dir / "sample.asf").string(), "--report", (dir / "r.svg").string(), "-o",
                                  "/nonexistent/o.json", fifo.string()},
                                 5.0);
    CHECK(piped.signal == 0);
    CHECK(piped.err.find("/nonexistent/o.json: cannot write output: folder /nonexistent") != std::string::npos);
    fs::remove(fifo);
    // --force with a folder where the last piece goes: refused before any piece is committed.
    const Run first = run_cli({"--split", pieces.string(), input.string()});
    REQUIRE(first.status == 0);
    const std::vector<std::string> names = all_files(pieces);
    REQUIRE(names.size() >= 3);
    for (const std::string& name : names) fs::remove(pieces / name);
    fs::create_directory(pieces / names.back());
    const Run forced = run_cli({"--split", pieces.string(), "--force", "-o", (dir / "o.json").string(), input.string()});
    CHECK(forced.status == 1);
    CHECK(forced.err.find((pieces / names.back()).string() + ": is a directory") != std::string::npos);
    CHECK(all_files(pieces) == std::vector<std::string>{names.back()});
    CHECK_FALSE(fs::exists(dir / "o.json"));
    // A split folder that cannot be created is refused before the work too.
    const Run blocked = run_cli({"--split", (dir / "sample.asf" / "pieces").string(), "-o", (dir / "o.json").string(), input.string()});
    CHECK(blocked.status == 1);
    CHECK(blocked.err.find("cannot create output directory") != std::string::npos);
    CHECK(blocked.seconds < 0.5 * test_support::sanitizer_slowdown);
    CHECK_FALSE(fs::exists(dir / "o.json"));
}

TEST_CASE("-o over an existing file keeps its permissions, a new file gets the umask's") {
    const fs::path dir = scratch("modes");
    const fs::path target = dir / "private.json";
    spit(target, "old\n");
    fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write);
    const Run r = run_cli({"-o", target.string(), sample_amc()});
    REQUIRE(r.status == 0);
    CHECK(read_text(target).find("\"cuts\"") != std::string::npos);
    CHECK(fs::status(target).permissions() == (fs::perms::owner_read | fs::perms::owner_write));
    fs::permissions(target, fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read | fs::perms::others_read |
                                fs::perms::owner_exec);
    REQUIRE(run_cli({"-o", target.string(), sample_amc()}).status == 0);
    CHECK(fs::status(target).permissions() == (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read |
                                               fs::perms::others_read | fs::perms::owner_exec));
    const fs::path fresh = dir / "fresh.json";
    REQUIRE(run_cli({"-o", fresh.string(), sample_amc()}, [] { ::umask(027); }).status == 0);
    CHECK(fs::status(fresh).permissions() == (fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read));
}

TEST_CASE("every terminating signal removes the temporary files, a file size limit fails cleanly") {
    const fs::path dir = scratch("more-signals");
    const fs::path target = dir / "result.json";
    const std::vector<std::string> inputs = linked_samples(dir, 12);
    int interrupted = 0;
    for (const int signal : {SIGQUIT, SIGPIPE, SIGUSR1, SIGUSR2, SIGALRM, SIGXFSZ, SIGXCPU, SIGVTALRM}) {
        INFO("signal " << signal);
        spit(target, "previous result\n");
        const fs::path pieces = dir / ("pieces-" + std::to_string(signal));
        std::vector<std::string> args{"-j", "1", "--asf", sample_asf(), "--split", pieces.string(), "-o", target.string()};
        args.insert(args.end(), inputs.begin(), inputs.end());
        // No core file for the signals whose default action dumps one.
        const Child child = start_cli(args, [] {
            const rlimit no_core{0, 0};
            ::setrlimit(RLIMIT_CORE, &no_core);
        });
        const bool writing = signal_while_writing(child, pieces, signal);
        const Run r = wait_for(child);
        if (!writing) continue;
        ++interrupted;
        CHECK(r.signal == signal);
        CHECK(hidden_files(pieces).empty());
        CHECK(all_files(pieces).empty());   // pieces are committed together with the result, after it is staged
        CHECK(read_text(target) == "previous result\n");
        CHECK(hidden_files(dir).empty());
    }
    CHECK(interrupted >= 6);   // the pieces of 12 inputs take a while: most signals arrive in time
    // `ulimit -f 100` (51,200 bytes) with --split: pieces larger than that cannot be written.
    const fs::path pieces = dir / "pieces";
    const Run limited = run_cli({"--split", pieces.string(), "-o", target.string(), sample_amc()}, [] {
        const rlimit small{100 * 512, 100 * 512};
        ::setrlimit(RLIMIT_FSIZE, &small);
    });
    CHECK(limited.status == 1);
    CHECK(lines(limited.err) == 1);
    CHECK(limited.err.find("cannot write output file: File too large") != std::string::npos);
    CHECK(all_files(pieces).empty());
    CHECK(read_text(target) == "previous result\n");
}

TEST_CASE("split refuses a pipe before reading it, and an input changed since it was segmented") {
    const fs::path dir = scratch("split-twice");
    const fs::path fifo = dir / "take.amc";
    REQUIRE(::mkfifo(fifo.c_str(), 0600) == 0);
    const Run r = run_cli({"--asf", sample_asf(), "--split", (dir / "pieces").string(), fifo.string()});
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err.find(fifo.string() + ": cannot split: expected a regular file") != std::string::npos);
    CHECK(r.seconds < 1.0 * test_support::sanitizer_slowdown);   // never opened: opening a FIFO nobody writes would hang
    CHECK_FALSE(fs::exists(dir / "pieces"));
}

namespace {

// The sample recording `copies` times over as one AMC file (frames renumbered): 3,600 frames a copy.
fs::path long_recording(const fs::path& dir, int copies) {
    std::istringstream in(read_text(sample_amc()));
    std::string header, frames, line;
    bool in_frames = false;
    while (std::getline(in, line)) {
        const bool number = !line.empty() && std::all_of(line.begin(), line.end(), [](char c) { return c >= '0' && c <= '9'; });
        in_frames = in_frames || number;
        if (!in_frames) header += line + "\n";
        else if (!number) frames += line + "\n";
        else frames += "#\n";   // a frame number, written below
    }
    const fs::path path = dir / "long.amc";
    std::ofstream out(path, std::ios::binary);
    out << header;
    long number = 0;
    for (int c = 0; c < copies; ++c)
        for (std::size_t at = 0; at < frames.size();) {
            const std::size_t end = frames.find('\n', at) + 1;
            if (frames.compare(at, 2, "#\n") == 0) out << ++number << "\n";
            else out.write(frames.data() + at, static_cast<std::streamsize>(end - at));
            at = end;
        }
    return path;
}

}  // namespace

TEST_CASE("option values do not drive memory or time without bound") {
    const fs::path dir = scratch("option-bounds");
    const fs::path recording = long_recording(dir, 13);   // 46,800 frames, 3,120 clips
    const std::string asf = sample_asf();
    struct Case {
        std::vector<std::string> options;
        std::string input;
        int status;
        std::string message;
    };
    // Before: --sigma 1e6 took 3.6 GB on 4,579 frames (a band 3 sigma wide whatever the clips),
    // --neighbours 100000 1.2 GB on 45,790, --k 4579 over 60 s before "too few frames".
    const std::string sample = sample_amc();   // 3,600 frames, 240 clips
    const std::vector<Case> cases{
        {{"--sigma", "1e6"}, sample, 0, ""},
        {{"--sigma", "1e6", "--neighbours", "100000"}, sample, 0, ""},
        {{"--k", "3600"}, sample, 1, "too few frames to segment: 3600 frames make 1 clip(s) of 3600"},
        {{"--k", "100000"}, sample, 1, "too few frames to segment: 3600 frames make 1 clip(s) of 100000"},
        {{"--neighbours", "100000"}, recording.string(), 0, ""},
        {{"--k", "46800"}, recording.string(), 1, "too few frames to segment: 46800 frames make 1 clip(s) of 46800"},
        {{"--k", "20000", "--m", "2", "--min-segment", "1"}, recording.string(), 0, ""},   // 3 clips of up to 20,000 frames: PCA O(k d^2)
    };
    for (const Case& c : cases) {
        std::vector<std::string> args{"--asf", asf, "--method", "paper"};   // sigma, K and k are its options
        args.insert(args.end(), c.options.begin(), c.options.end());
        args.push_back(c.input);
        const Run r = run_cli(args);
        INFO(args[4] << " " << args[5] << " " << c.input << ": " << r.err << " in " << r.seconds << " s, " << r.max_rss_kb << " kB");
        CHECK(r.status == c.status);
        if (c.status == 0) CHECK(nlohmann::json::parse(r.out).at("frames") == (c.input == sample ? 3600 : 46800));
        else CHECK(r.err.find(c.input + ": " + c.message) != std::string::npos);
        CHECK(r.max_rss_kb < 100 * 1024 * test_support::sanitizer_slowdown);
        CHECK(r.seconds < 10.0 * test_support::sanitizer_slowdown);
    }
}

TEST_CASE("truth and joint-map readers: binary data is an error on its line, in bounded memory") {
    const std::string bvh = test_support::test_data("cgspeed.bvh");
    for (const std::string device : {"/dev/zero", "/dev/urandom"}) {
        for (const std::vector<std::string>& args :
             {std::vector<std::string>{"eval", "--truth", device, sample_amc()},
              std::vector<std::string>{"--report", (scratch("truth-devices") / "r.svg").string(), "--truth", device, sample_amc()},
              std::vector<std::string>{"--joint-map", device, bvh}}) {
            const Run r = run_cli(args);
            INFO(args[0] << " " << device << ": " << r.err << " in " << r.seconds << " s, " << r.max_rss_kb << " kB");
            CHECK(r.status == 1);
            CHECK(lines(r.err) == 1);
            // /dev/urandom has a NUL within a few hundred bytes, almost surely on line 1 or 2.
            CHECK(r.err.find(device + ":") != std::string::npos);
            CHECK(r.err.find(": expected text, found a NUL byte (binary data?)") != std::string::npos);
            CHECK(r.seconds < 2.0 * test_support::sanitizer_slowdown);
            CHECK(r.max_rss_kb < 100 * 1024 * test_support::sanitizer_slowdown);
            CHECK(r.out.empty());
        }
    }
}

#if !defined(__SANITIZE_ADDRESS__)   // AddressSanitizer reserves terabytes of address space: no RLIMIT_AS
TEST_CASE("running out of memory reading a truth file names the file") {
    const fs::path dir = scratch("truth-memory");
    const fs::path truth = dir / "many-lines.tsv";
    {
        std::ofstream out(truth, std::ios::binary);
        const std::string block(1 << 20, '\n');
        for (int mb = 0; mb < 24; ++mb) out << block;   // 25 million lines, each held as a string
        out << "x\n";
    }
    const Run r = run_cli({"eval", "--truth", truth.string(), sample_amc()}, [] {
        const rlimit space{512u << 20, 512u << 20};
        ::setrlimit(RLIMIT_AS, &space);
    });
    INFO(r.err);
    CHECK(r.status == 1);
    CHECK(lines(r.err) == 1);
    CHECK(r.err == "mocapseg-cli: " + truth.string() + ": out of memory reading the ground-truth file\n");
}
#endif

TEST_CASE("error messages quote at most ~80 characters of a huge line") {
    const fs::path dir = scratch("long-lines");
    const std::string header = test_support::read_text(test_support::test_data("cgspeed.bvh"));
    const std::string hierarchy = header.substr(0, header.find("MOTION"));
    const fs::path long_value = dir / "long-value.bvh";
    spit(long_value, hierarchy + "MOTION\nFrames: 1\nFrame Time: 0.0083\n" + std::string(60 << 20, 'x') + "\n");
    const fs::path long_truth = dir / "long-line.tsv";
    spit(long_truth, std::string(50 << 20, 't') + "\n");
    for (const std::vector<std::string>& args : {std::vector<std::string>{long_value.string()},
                                                 std::vector<std::string>{"eval", "--truth", long_truth.string(), sample_amc()}}) {
        const Run r = run_cli(args);
        INFO(r.err.substr(0, 300) << " in " << r.seconds << " s, " << r.max_rss_kb << " kB");
        CHECK(r.status == 1);
        CHECK(lines(r.err) == 1);
        CHECK(r.err.size() < 400);   // was 240 MB after 21 s and 1.4 GB
        CHECK(r.seconds < 10.0 * test_support::sanitizer_slowdown);
        CHECK(r.max_rss_kb < 300 * 1024 * test_support::sanitizer_slowdown);
    }
    const Run value = run_cli({long_value.string()});
    CHECK(value.err.find(long_value.string() + ":") != std::string::npos);
    CHECK(value.err.find("'" + std::string(80, 'x') + "\xE2\x80\xA6'") != std::string::npos);
}

namespace {

// The rows of RFC 4180 CSV text, each a list of fields.
std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
    std::vector<std::vector<std::string>> rows(1, std::vector<std::string>(1));
    bool quoted = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (quoted) {
            if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') rows.back().back() += '"', ++i;
            else if (c == '"') quoted = false;
            else rows.back().back() += c;
        } else if (c == '"') {
            quoted = true;
        } else if (c == ',') {
            rows.back().emplace_back();
        } else if (c == '\n') {
            rows.emplace_back(1);
        } else {
            rows.back().back() += c;
        }
    }
    if (rows.back() == std::vector<std::string>(1)) rows.pop_back();
    return rows;
}

}  // namespace

TEST_CASE("batch CSV quotes the input column (RFC 4180), text output escapes control characters") {
    const fs::path dir = scratch("names");
    const std::vector<std::string> names{"x,\"q\".amc", "new\nline.amc", "plain.amc"};
    std::vector<std::string> args{"--format", "csv", "--asf", sample_asf()};
    for (const std::string& name : names) {
        fs::create_symlink(sample_amc(), dir / name);
        args.push_back((dir / name).string());
    }
    const Run csv = run_cli(args);
    REQUIRE(csv.status == 0);
    const auto rows = parse_csv(csv.out);
    REQUIRE(rows.size() > 3);
    // A batch's columns (README): input, a result's columns, and error, empty where there is none.
    CHECK(rows[0] == std::vector<std::string>{"input", "start_frame", "end_frame", "start_s", "end_s", "cluster",
                                              "behaviour", "error"});
    std::set<std::string> inputs;
    for (std::size_t r = 1; r < rows.size(); ++r) {
        CHECK(rows[r].size() == 8);
        CHECK(rows[r].back().empty());
        inputs.insert(rows[r][0]);
    }
    CHECK(inputs == std::set<std::string>{(dir / names[0]).string(), (dir / names[1]).string(), (dir / names[2]).string()});
    CHECK(csv.out.find("\"" + dir.string() + "/x,\"\"q\"\".amc\",1,") != std::string::npos);
    CHECK(csv.out.find((dir / "plain.amc").string() + ",1,") != std::string::npos);   // unquoted when it needs none
    // A file that fails keeps its row, its name quoted the same way.
    const std::string gone = (dir / "gone,\"q\".amc").string();
    const Run failed = run_cli({"--format", "csv", "--asf", sample_asf(), gone, (dir / "plain.amc").string()});
    CHECK(failed.status == 1);
    const auto failed_rows = parse_csv(failed.out);
    REQUIRE(failed_rows.size() > 2);
    CHECK(failed_rows[1].size() == 8);
    CHECK(failed_rows[1].front() == gone);
    CHECK_FALSE(failed_rows[1].back().empty());

    const fs::path escape = dir / "red\x1B[31m.amc";
    fs::create_symlink(sample_amc(), escape);
    const Run text = run_cli({"--format", "text", "--asf", sample_asf(), escape.string(), (dir / names[1]).string()});
    REQUIRE(text.status == 0);
    CHECK(text.out.find('\x1B') == std::string::npos);
    CHECK(text.out.find(dir.string() + "/red\\x1B[31m.amc: 3600 frames") != std::string::npos);
    CHECK(text.out.find(dir.string() + "/new\\x0Aline.amc: 3600 frames") != std::string::npos);
    // An error naming such a file is still one line.
    const Run missing = run_cli({"--asf", sample_asf(), (dir / "gone\nfor good.amc").string()});
    CHECK(missing.status == 1);
    CHECK(lines(missing.err) == 1);
    CHECK(missing.err.find(dir.string() + "/gone\\x0Afor good.amc: cannot open AMC file") != std::string::npos);
}

TEST_CASE("a motionless recording is one segment (identical frames, all zeros, BVH)") {
    const fs::path dir = scratch("motionless");
    // The sample's first frame block, 10,000 times; the same with every value 0; a BVH frame 10,000 times.
    std::istringstream sample(read_text(sample_amc()));
    std::string header, line;
    std::vector<std::string> frame;
    while (std::getline(sample, line) && line != "1") header += line + "\n";
    while (std::getline(sample, line) && line != "2") frame.push_back(line);
    std::string still = header, zeros = header;
    for (int f = 1; f <= 10000; ++f) {
        still += std::to_string(f) + "\n";
        zeros += std::to_string(f) + "\n";
        for (const std::string& bone : frame) {
            still += bone + "\n";
            std::istringstream words(bone);
            std::string name, value;
            words >> name;
            zeros += name;
            while (words >> value) zeros += " 0";
            zeros += "\n";
        }
    }
    spit(dir / "still.amc", still);
    spit(dir / "zeros.amc", zeros);
    const std::string bvh = read_text(test_support::test_data("cgspeed.bvh"));
    std::istringstream motion(bvh.substr(bvh.find("Frame Time:")));
    std::getline(motion, line);   // the Frame Time line
    std::getline(motion, line);   // the first frame
    std::string still_bvh = bvh.substr(0, bvh.find("MOTION")) + "MOTION\nFrames: 10000\nFrame Time: 0.0083333\n";
    for (int f = 0; f < 10000; ++f) still_bvh += line + "\n";
    spit(dir / "still.bvh", still_bvh);
    for (const std::string name : {"still.amc", "zeros.amc", "still.bvh"}) {
        const Run r = name == "still.bvh" ? run_cli({(dir / name).string()}) : run_cli({"--asf", sample_asf(), (dir / name).string()});
        INFO(name << ": " << r.err);
        REQUIRE(r.status == 0);
        const auto result = nlohmann::json::parse(r.out);
        CHECK(result.at("frames") == 10000);
        CHECK(result.at("cuts").empty());
        CHECK(result.at("segments").size() == 1);   // was 9 cuts
    }
}
