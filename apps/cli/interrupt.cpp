// SPDX-License-Identifier: MIT
#include "interrupt.hpp"

#include <mocapseg/base/atomic_file.hpp>

#include <csignal>
#include <thread>
#include <vector>

#include <pthread.h>
#include <unistd.h>

namespace cli {
namespace {

// Every signal whose default action ends the process and that a thread can wait for, less those
// inherited as ignored (e.g. SIGINT of a background job). SIGPIPE (a closed output pipe) and SIGXFSZ
// (`ulimit -f`) are among them: blocked, the write that raises them fails instead (EPIPE, EFBIG) and
// is reported like any failed write, its temporary file removed; sent by kill, they end the program
// as the others do. Faults of the program itself (SIGSEGV, SIGBUS, SIGFPE, SIGILL,
// SIGABRT, SIGTRAP, SIGSYS) are delivered to the faulting thread and cannot be waited for.
sigset_t stopping_signals() {
    std::vector<int> stopping{SIGHUP,  SIGINT,  SIGQUIT, SIGPIPE,   SIGALRM, SIGTERM, SIGUSR1, SIGUSR2,
                              SIGPOLL, SIGPROF, SIGVTALRM, SIGXCPU, SIGXFSZ};
#ifdef SIGPWR
    stopping.push_back(SIGPWR);
#endif
#ifdef SIGSTKFLT
    stopping.push_back(SIGSTKFLT);
#endif
    for (int signal = SIGRTMIN; signal <= SIGRTMAX; ++signal) stopping.push_back(signal);
    sigset_t signals;
    sigemptyset(&signals);
    for (const int signal : stopping) {
        struct sigaction current {};
        if (::sigaction(signal, nullptr, &current) == 0 && current.sa_handler != SIG_IGN) sigaddset(&signals, signal);
    }
    return signals;
}

// Dies of `signal` as if it had never been caught, so that the caller sees the usual status.
[[noreturn]] void die_of(int signal) {
    std::signal(signal, SIG_DFL);
    sigset_t just_this;
    sigemptyset(&just_this);
    sigaddset(&just_this, signal);
    ::pthread_sigmask(SIG_UNBLOCK, &just_this, nullptr);
    std::raise(signal);
    ::_exit(128 + signal);
}

}  // namespace

void remove_partial_outputs_on_termination() {
    // A signal handler may call almost nothing; a thread waiting in sigwait may call anything.
    static const sigset_t signals = stopping_signals();
    ::pthread_sigmask(SIG_BLOCK, &signals, nullptr);
    std::thread([] {
        int signal = 0;
        if (::sigwait(&signals, &signal) != 0) return;
        mocapseg::remove_uncommitted_files();
        die_of(signal);
    }).detach();
}

}  // namespace cli
