// SPDX-License-Identifier: MIT
#pragma once
// The one way the tests run the built mocapseg-cli (MOCAPSEG_CLI, defined by tests/CMakeLists.txt):
// a child process (fork/exec) whose exit status, signal, stdout, stderr, time and peak memory the
// test reads; run_cli() takes the arguments as they are (no shell), cli() a shell command line for
// the tests that use redirection and quoting.
//
//   const cli_run::Run r = cli_run::run_cli({"--format", "csv", "take.amc"});
//   CHECK(r.status == 0);
//   const cli_run::Run piped = cli_run::cli("--format text - --input-format bvh < " + cli_run::quoted(bvh));
#include "test_support.hpp"

#include <chrono>
#include <csignal>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <fcntl.h>
#include <pty.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace cli_run {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Run {
    int status = -1;        // exit code, or -1 when killed by a signal
    int signal = 0;         // the signal that killed it, or 0
    std::string out;
    std::string err;
    double seconds = 0.0;
    long max_rss_kb = 0;    // peak resident memory of the CLI process
};

/// This process's scratch folder, removed when the test program exits.
inline const fs::path& scratch_root() {
    struct Root {
        fs::path path = fs::temp_directory_path() / ("mocapseg-faults-" + std::to_string(::getpid()));
        ~Root() {
            std::error_code ignored;
            fs::permissions(path, fs::perms::owner_all, fs::perm_options::add, ignored);
            for (auto it = fs::recursive_directory_iterator(path, ignored); it != fs::recursive_directory_iterator();
                 it.increment(ignored))
                if (!it->is_symlink(ignored))  // chmod follows links: it would change the data they point at
                    fs::permissions(it->path(), fs::perms::owner_all, fs::perm_options::add, ignored);
            fs::remove_all(path, ignored);
        }
    };
    static const Root root;
    return root.path;
}

/// A fresh, empty folder for one test.
inline fs::path scratch(const std::string& name) {
    const fs::path dir = scratch_root() / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

struct Child {
    pid_t pid = -1;
    fs::path out, err;
    Clock::time_point start;
};

/// `program` and `args` as execv takes them (valid while they are), ending in a null pointer.
inline std::vector<char*> argv_of(const std::string& program, const std::vector<std::string>& args) {
    std::vector<char*> argv{const_cast<char*>(program.c_str())};
    for (const std::string& arg : args) argv.push_back(const_cast<char*>(arg.c_str()));
    argv.push_back(nullptr);
    return argv;
}

/// Starts `program` with `args`, its stdout and stderr going to files in the scratch folder;
/// `in_child` runs in the child just before exec (e.g. to set a resource limit).
inline Child start_program(const std::string& program, const std::vector<std::string>& args,
                           const std::function<void()>& in_child = {}) {
    static int runs = 0;
    Child child;
    child.out = scratch_root() / ("stdout-" + std::to_string(++runs));
    child.err = scratch_root() / ("stderr-" + std::to_string(runs));
    fs::create_directories(scratch_root());
    std::vector<char*> argv = argv_of(program, args);
    child.start = Clock::now();
    child.pid = ::fork();
    REQUIRE(child.pid >= 0);
    if (child.pid == 0) {
        const int out = ::open(child.out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        const int err = ::open(child.err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
        if (out < 0 || err < 0 || ::dup2(out, 1) < 0 || ::dup2(err, 2) < 0) ::_exit(126);
        // A test run in the background inherits SIGINT ignored; the CLI must see signals as a user's shell sends them.
        for (const int signal : {SIGINT, SIGTERM, SIGHUP}) std::signal(signal, SIG_DFL);
        sigset_t none;
        sigemptyset(&none);
        ::sigprocmask(SIG_SETMASK, &none, nullptr);
        if (in_child) in_child();
        ::execv(argv[0], argv.data());
        ::_exit(127);
    }
    return child;
}

/// Starts mocapseg-cli with `args` (see start_program).
inline Child start_cli(const std::vector<std::string>& args, const std::function<void()>& in_child = {}) {
    return start_program(MOCAPSEG_CLI, args, in_child);
}

// Starts mocapseg-cli with TMPDIR set to `tmp` and standard input the read end of a pipe; returns the
// child and the pipe's write end, which the caller writes to and closes.
inline std::pair<Child, int> start_cli_on_pipe(const std::vector<std::string>& args, const fs::path& tmp) {
    int pipe_ends[2];
    REQUIRE(::pipe(pipe_ends) == 0);
    const Child child = start_cli(args, [&] {
        ::setenv("TMPDIR", tmp.c_str(), 1);
        ::dup2(pipe_ends[0], 0);
        ::close(pipe_ends[0]);
        ::close(pipe_ends[1]);
    });
    ::close(pipe_ends[0]);
    return {child, pipe_ends[1]};
}

inline Run wait_for(const Child& child) {
    int raw = 0;
    rusage usage{};
    REQUIRE(::wait4(child.pid, &raw, 0, &usage) == child.pid);
    Run r;
    r.seconds = std::chrono::duration<double>(Clock::now() - child.start).count();
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    r.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
    r.max_rss_kb = usage.ru_maxrss;
    r.out = test_support::read_text(child.out);
    r.err = test_support::read_text(child.err);
    return r;
}

/// Runs mocapseg-cli with `args` (no shell) and waits for it.
inline Run run_cli(const std::vector<std::string>& args, const std::function<void()>& in_child = {}) {
    return wait_for(start_cli(args, in_child));
}

// Whether the child has ended, without reaping it (wait_for still can).
inline bool ended(const Child& child) {
    siginfo_t info{};
    return ::waitid(P_PID, static_cast<id_t>(child.pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == child.pid;
}

// Runs mocapseg-cli with stderr (and stdin) on a pseudo-terminal and stdout to a file: what the
// terminal showed, and the stdout.
inline Run run_cli_on_terminal(const std::vector<std::string>& args) {
    const auto out = scratch("progress-terminal") / "stdout";
    int master = -1;
    const pid_t child = forkpty(&master, nullptr, nullptr, nullptr);
    REQUIRE(child >= 0);
    if (child == 0) {
        const int file = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (file < 0 || dup2(file, STDOUT_FILENO) < 0) _exit(127);
        const std::string program = MOCAPSEG_CLI;   // outlives argv, which points into it
        std::vector<char*> argv = argv_of(program, args);
        execv(argv[0], argv.data());
        _exit(127);
    }
    Run r;
    char buffer[4096];
    for (ssize_t got; (got = ::read(master, buffer, sizeof buffer)) > 0;) r.err.append(buffer, static_cast<std::size_t>(got));
    int status = 0;
    waitpid(child, &status, 0);
    ::close(master);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = test_support::read_text(out);
    return r;
}

/// Single-quotes `text` for the shell.
inline std::string quoted(const std::string& text) {
    std::string out = "'";
    for (const char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

/// Runs the shell command line `mocapseg-cli ARGS` (`args` shell-quoted where needed) and waits for it.
inline Run cli(const std::string& args) {
    const std::vector<std::string> shell{"-c", quoted(MOCAPSEG_CLI) + " " + args};
    Child child = start_program("/bin/sh", shell);
    return wait_for(child);
}

}  // namespace cli_run
