// SPDX-License-Identifier: MIT
#pragma once
// Stopping mocapseg-cli (Ctrl-C, kill, a closed terminal) leaves no temporary output files behind.

namespace cli {

/// Makes every signal that would end the program (SIGINT, SIGTERM, SIGHUP, SIGQUIT, SIGUSR1, ...;
/// not the program's own faults such as SIGSEGV) first remove the temporary files of unfinished
/// outputs (mocapseg::remove_uncommitted_files), then end the program by that signal as usual. Call
/// it first thing in main, before any other thread starts: it blocks those signals in every thread
/// and waits for them on a thread of its own. Signals the program inherited as ignored stay ignored.
/// A write into a closed pipe or past `ulimit -f` then fails (EPIPE, EFBIG) as an ordinary error.
void remove_partial_outputs_on_termination();

}  // namespace cli
