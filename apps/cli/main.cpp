// SPDX-License-Identifier: MIT
// mocapseg-cli: segments motion-capture files into behaviours and prints the cut points.
//
//   mocapseg-cli --k 15 --m 10 86_01.amc            JSON on stdout
//   mocapseg-cli --format csv -o cuts.csv take.bvh   CSV written atomically
//
// Exit codes: 0 ok, 1 an input or processing error, 2 a usage error.
#include "commands.hpp"
#include "interrupt.hpp"

#include <mocapseg/error.hpp>

#include <CLI/CLI.hpp>

#include <iostream>

#ifdef __GLIBC__
#include <malloc.h>
#endif

int main(int argc, char** argv) {
#ifdef __GLIBC__
    // Blocks of 32 kB and more come from the system and go back to it when freed (glibc would raise
    // this threshold as large blocks are freed and then serve them from a heap that fragments between
    // the workers of a batch): with release_freed_memory between files, a batch's peak stays at two
    // pipelines whatever its number of files (mocapseg-bench measures it).
    mallopt(M_MMAP_THRESHOLD, 32 * 1024);
#endif
    cli::remove_partial_outputs_on_termination();
    // Named, so usage lines say mocapseg-cli rather than the path it was started by.
    CLI::App app{"mocapseg-cli: cut motion-capture recordings (ASF/AMC, BVH, FBX, glTF, Collada) into distinct behaviours", "mocapseg-cli"};
    app.set_version_flag("--version", "mocapseg-cli 0.1.0");
    cli::SegmentCommand segment;
    segment.add_to(app);
    cli::EvalCommand eval;
    eval.add_to(app);
    cli::ConvertCommand convert;
    convert.add_to(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
        return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
        return app.exit(e);
    } catch (const CLI::ParseError& e) {
        std::cerr << "mocapseg-cli: " << e.what() << " (run with --help for usage)\n";
        return cli::exit_usage;
    }
    try {
        if (eval.selected()) return eval.run();
        if (convert.selected()) return convert.run();
        return segment.run();
    } catch (const cli::UsageError& e) {
        std::cerr << "mocapseg-cli: " << e.what() << " (run with --help for usage)\n";
        return cli::exit_usage;
    } catch (const mocapseg::OptionError& e) {  // e.g. --median-window 4
        std::cerr << "mocapseg-cli: " << cli::with_flags(e.what()) << " (run with --help for usage)\n";
        return cli::exit_usage;
    } catch (const std::exception& e) {  // e.g. out of memory: still one line and exit 1, not an abort
        std::cerr << "mocapseg-cli: " << cli::with_flags(e.what()) << "\n";
        return cli::exit_failed;
    }
}
