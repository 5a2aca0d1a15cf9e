// SPDX-License-Identifier: MIT
// `mocapseg-cli convert --to bvh [--asf S.asf] take.amc -o take.bvh`: CMU data (and FBX/glTF/Collada
// animation) as BVH for Blender, MotionBuilder and other tools.
#include "commands.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/features/convert.hpp>

#include <filesystem>

namespace cli {

namespace fs = std::filesystem;

void ConvertCommand::add_to(CLI::App& app) {
    command_ = app.add_subcommand("convert", "write a motion file in another format: AMC (with its ASF) or FBX/glTF/Collada as BVH");
    command_->add_option("--to", to_, "the output format")->check(CLI::IsMember({"bvh"}))->required();
    command_->add_option("--asf", input_.asf, "ASF skeleton of an AMC input (default: SS.asf beside SS_TT.amc)");
    command_->add_option("--animation", input_.animation, "the animation of a scene input, NAME or INDEX (default: the only one)");
    command_->add_option("--fps", input_.fps, "AMC: its frame rate (default 120); scene: the rate to sample at (default: its keys')")
        ->check(CLI::Range(1e-6, 1e6));
    command_->add_option("-o,--output", output_, "the BVH file to write (atomically)")->required();
    command_->add_option("input", input_file_, "the motion file to convert")->required();
}

int ConvertCommand::run() {
    const std::vector<std::string> read = files_read({input_file_}, input_, {});
    std::error_code ec;
    for (const std::string& file : read)
        if (fs::equivalent(file, output_, ec))
            throw UsageError("-o " + output_ + " is " + (file == input_file_ ? "the input" : "a file the conversion reads") +
                             "; name another output");
    write_output(output_, mocapseg::convert_to_bvh(input_file_, input_));
    return exit_ok;
}

}  // namespace cli
