// SPDX-License-Identifier: MIT
#pragma once
// A synthetic recording with known cuts: a CMU-style skeleton (ASF), its motion (AMC) and the truth
// (a TSV in the format of truth/barbic2004.tsv), made from a seed alone, so tests, examples and
// benchmarks need no downloaded data.
//
//   mocapseg::SyntheticOptions options;          // 3600 frames (30 s at 120 fps), seed 1
//   mocapseg::SyntheticRecording r = mocapseg::make_synthetic(options);
//   // r.asf, r.amc, r.truth_tsv: the file contents; r.cuts == {600, 1200, 1800, 2400, 3000}
//
//   mocapseg::write_synthetic_files("data", options);     // data/sample.asf, .amc, _truth.tsv
//
//   options.frames = 1000000;                             // long recordings: stream the AMC
//   std::ofstream out("long.amc");
//   mocapseg::write_synthetic_amc(out, options);
//
// The motion is a cycle of behaviours (by default walk, jump, walk, punch, leg_kick, squat), each
// `segment_seconds` long with its own periodic pattern over the 14 feature joints, joined by
// cross-fades of `transition_seconds`, with small uniform noise on every rotation. Each segment
// varies its behaviour's amplitude, tempo and phase a little, drawn from the seed. A transition
// is only made (and a cut reported) when the segment after it gets at least half its length, so
// the last segment lasts between 0.5 and 1.5 segments.
//
// The output is a pure function of the options: the same options give the same bytes (numbers are
// written with 4 decimals by integer arithmetic, independent of locale and standard library).
// Frame numbers in the AMC and in the truth are 1-based. An AMC carries no frame rate and readers
// assume 120 fps, so tell them when `fps` differs.
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

namespace mocapseg {

enum class Behaviour { walk, jump, punch, leg_kick, squat, arm_circle };

/// The behaviour's name as written in the truth: "walk", "jump", "punch", "leg_kick", "squat",
/// "arm_circle".
std::string behaviour_name(Behaviour behaviour);

/// The behaviour called `name`; throws mocapseg::Error listing the known names otherwise.
Behaviour parse_behaviour(const std::string& name);

/// walk, jump, walk, punch, leg_kick, squat: 30 s at the default segment length.
std::vector<Behaviour> default_sequence();

struct SyntheticOptions {
    long frames = 3600;                 // 30 s at 120 fps
    std::uint64_t seed = 1;
    double fps = 120;
    double segment_seconds = 5.0;       // nominal length of each behaviour
    double transition_seconds = 0.5;    // length of each cross-fade, centred on the cut
    double noise_degrees = 0.2;         // half-width of the uniform noise added to every rotation
    std::vector<Behaviour> sequence = default_sequence();  // cycled; neighbours (also last -> first) differ
    std::string name = "sample";        // trial name in the truth and stem of the written files
};

/// Throws mocapseg::Error naming the first option that cannot work.
void validate(const SyntheticOptions& options);

/// One cut between two behaviours, as 1-based frames: the cross-fade covers earliest..latest and
/// most_likely is the last frame on which the old behaviour weighs more than the new one.
struct SyntheticCut {
    long earliest = 0;
    long most_likely = 0;
    long latest = 0;
    Behaviour before = Behaviour::walk;
    Behaviour after = Behaviour::walk;
};

/// The cuts of the recording `options` describes, in time order (cheap: no motion is made).
std::vector<SyntheticCut> synthetic_cuts(const SyntheticOptions& options);

/// The ASF skeleton (the same for all options): the bones and dofs of the CMU subject-86 skeleton.
std::string synthetic_asf();

/// Writes the AMC frame by frame, in bounded memory for any number of frames.
void write_synthetic_amc(std::ostream& out, const SyntheticOptions& options);

/// The truth TSV: header `trial cut_index earliest most_likely latest label_before_cut`, one row per cut.
std::string synthetic_truth_tsv(const SyntheticOptions& options);

struct SyntheticRecording {
    std::string asf;
    std::string amc;
    std::string truth_tsv;
    std::vector<long> cuts;                  // most_likely frame of each cut
    std::vector<SyntheticCut> transitions;   // the cuts in full
};

/// The whole recording in memory; for very long recordings use write_synthetic_amc instead.
SyntheticRecording make_synthetic(const SyntheticOptions& options);

/// Writes DIR/NAME.asf, DIR/NAME.amc and DIR/NAME_truth.tsv (NAME = options.name), each through a
/// mocapseg::AtomicFile (complete or absent, the AMC streamed), creating DIR if needed. Throws mocapseg::Error naming the
/// file that could not be written.
void write_synthetic_files(const std::string& directory, const SyntheticOptions& options);

}  // namespace mocapseg
