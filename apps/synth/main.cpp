// SPDX-License-Identifier: MIT
// mocapseg-synth: writes the synthetic recording (skeleton, motion, truth) with known cuts.
//
//   mocapseg-synth --out-dir data                      # data/sample.asf, sample.amc, sample_truth.tsv
//   mocapseg-synth --out-dir /tmp/long --frames 1000000 --seed 7 --sequence walk,squat,arm_circle
#include "mocapseg/error.hpp"
#include "mocapseg/io/synthetic.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
    mocapseg::SyntheticOptions options;
    std::string out_dir;
    std::vector<std::string> sequence;
    for (mocapseg::Behaviour behaviour : options.sequence) sequence.push_back(mocapseg::behaviour_name(behaviour));

    CLI::App app{"Writes a synthetic CMU-style recording with known cuts: DIR/NAME.asf, DIR/NAME.amc and "
                 "DIR/NAME_truth.tsv (120 fps, behaviours of 5 s joined by 0.5 s cross-fades)."};
    app.add_option("--out-dir", out_dir, "Directory to write to (created if missing)")->required();
    app.add_option("--name", options.name, "Trial name: stem of the files and first column of the truth")
        ->capture_default_str();
    app.add_option("--frames", options.frames, "Number of frames")->capture_default_str();
    app.add_option("--seed", options.seed, "Seed of the noise and of each segment's variation")->capture_default_str();
    app.add_option("--sequence", sequence,
                   "Behaviours, cycled: walk, jump, punch, leg_kick, squat, arm_circle (neighbours differ)")
        ->delimiter(',')
        ->capture_default_str();
    CLI11_PARSE(app, argc, argv);

    try {
        options.sequence.clear();
        for (const std::string& name : sequence) options.sequence.push_back(mocapseg::parse_behaviour(name));
        mocapseg::write_synthetic_files(out_dir, options);
        const std::string stem = out_dir + "/" + options.name;
        std::cout << "wrote " << stem << ".asf, " << stem << ".amc, " << stem << "_truth.tsv: " << options.frames
                  << " frames, " << mocapseg::synthetic_cuts(options).size() << " cuts\n";
    } catch (const mocapseg::Error& error) {
        std::cerr << "mocapseg-synth: " << error.what() << '\n';
        return 1;
    }
    return 0;
}
