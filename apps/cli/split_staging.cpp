// SPDX-License-Identifier: MIT
#include "split_staging.hpp"

#include <mocapseg/error.hpp>
#include <mocapseg/features/motion_source.hpp>
#include <mocapseg/io/motion_format.hpp>

#include <algorithm>
#include <filesystem>
#include <utility>

namespace cli {

void stage_splits(const std::vector<std::string>& files, const Segments& segments,
                  const std::vector<std::optional<mocapseg::FileStamp>>& stamps, const std::string& folder, bool force,
                  const std::string& asf, const std::vector<std::string>& read, std::vector<std::string> targets,
                  mocapseg::OutputSet& outputs) {
    std::vector<std::string> pieces;
    for (std::size_t i = 0; i < files.size(); ++i)
        if (segments[i]) {
            const std::vector<std::string> paths = mocapseg::split_paths(files[i], *segments[i], folder);
            pieces.insert(pieces.end(), paths.begin(), paths.end());
        }
    if (!force) mocapseg::require_absent(pieces);
    std::vector<std::string> sorted = pieces;
    std::sort(sorted.begin(), sorted.end());
    const auto twice = std::adjacent_find(sorted.begin(), sorted.end());
    if (twice != sorted.end())
        throw mocapseg::Error(*twice, "would be written for two inputs; split inputs with the same trial name separately");
    targets.insert(targets.end(), pieces.begin(), pieces.end());
    // The skeleton goes beside AMC pieces, so each one segments as it is; once per subject.
    std::vector<std::string> split, skeletons;
    for (std::size_t i = 0; i < files.size(); ++i)
        if (segments[i]) {
            const bool amc = mocapseg::motion_format(files[i]) == mocapseg::MotionFormat::amc;
            split.push_back(files[i]);
            skeletons.push_back(!amc ? "" : asf.empty() ? mocapseg::find_skeleton(files[i]) : asf);
        }
    const std::vector<std::string> copies = mocapseg::split_skeletons(split, skeletons, folder);
    std::error_code ec;
    std::filesystem::create_directories(folder, ec);   // checked to be creatable before the work
    if (ec) throw mocapseg::Error(folder, "cannot create output directory: " + ec.message());
    mocapseg::check_outputs(read, targets);
    for (std::size_t i = 0, k = 0; i < files.size(); ++i) {   // k: the index of files[i] in `split`
        if (!segments[i]) continue;
        const mocapseg::SplitOptions options{force, skeletons[k], !copies[k].empty(), stamps[i]};
        ++k;
        for (mocapseg::AtomicFile& file : mocapseg::stage_split(files[i], *segments[i], folder, options))
            outputs.add(std::move(file));
    }
}

}  // namespace cli
