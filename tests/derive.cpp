// SPDX-License-Identifier: MIT
// mocapseg-derive OUTDIR: writes the derived validation sets (tests/derived_sets.hpp) as files, one
// folder per set, so they can be run through mocapseg-cli and scored by `mocapseg-cli eval`:
//
//   mocapseg-derive build/derived
//   cd build/derived/trimmed_1.5_s && mocapseg-cli eval --truth cuts.tsv --truth labels.tsv *.amc
//   (the "..._at_30_fps" folders hold 30 fps motion: add --fps 30; "..._at_tempo_0.8" --fps 96 and
//   "..._at_tempo_1.25" --fps 150)
//
// OUTDIR must be new or empty; the files belong in the build tree or a temporary folder, never in
// the sources. Prints how each set was made and each splice's and graft's checks. Exit 0, 1 on an
// error (named), 77 without the development data.
#include "derived_sets.hpp"

#include <cstdio>
#include <exception>
#include <filesystem>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: mocapseg-derive OUTDIR   (a new or empty folder)\n");
        return 2;
    }
    const std::string cmu = MOCAPSEG_CMU_DATA, exercise = MOCAPSEG_EXERCISE_DATA, out = argv[1];
    if (!derived::development_available(cmu, exercise)) {
        std::printf("skipped: development data not found at %s and %s\n", cmu.c_str(), exercise.c_str());
        return 77;
    }
    try {
        namespace fs = std::filesystem;
        if (fs::exists(out) && (!fs::is_directory(out) || !fs::is_empty(out)))
            throw std::runtime_error(out + ": exists and is not an empty folder; name a new one");
        const std::vector<derived::DerivedSet> sets = derived::make_sets(derived::load_development(cmu, exercise));
        for (const derived::DerivedSet& set : sets) {
            const std::string folder = out + "/" + derived::file_stem(set.name);
            const std::vector<std::string> files = derived::write_set(set, folder);
            std::printf("%s: %zu takes -> %s (%zu files)\n  %s\n", set.name.c_str(), set.takes.size(), folder.c_str(), files.size(),
                        set.how.c_str());
            for (const derived::Take& take : set.takes)
                for (const derived::Splice& splice : take.splices) std::printf("  %s: %s\n", take.name.c_str(), derived::describe(splice).c_str());
            for (const std::string& note : set.notes) std::printf("  %s\n", note.c_str());
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "mocapseg-derive: %s\n", e.what());
        return 1;
    }
    return 0;
}
