#include "interrupt.hpp"

#include <mocapseg/outputs/atomic_file.hpp>

#include <csignal>
#include <thread>

#include <pthread.h>
#include <unistd.h>

namespace cli {
namespace {

// Those of SIGINT, SIGTERM and SIGHUP that are not ignored (e.g. SIGINT of a background job).
sigset_t stopping_signals() {
    sigset_t signals;
    sigemptyset(&signals);
    for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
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
