// SPDX-License-Identifier: MIT
// BVH reader: any bytes either stream into a consistent hierarchy and motion lines, the same ones
// read_bvh loads, or fail with mocapseg::Error. A hierarchy that parses also goes through the
// built-in joint maps and the feature set-up.
#include "fuzz_support.hpp"

#include <mocapseg/io/bvh.hpp>
#include <mocapseg/features/extractor.hpp>

#include <cmath>
#include <vector>

namespace {

void check_hierarchy(const mocapseg::BvhHierarchy& h) {
    using fuzz::check;
    check(!h.joints.empty() && h.joints[0].parent == -1, "joint 0 is not a parentless root");
    int channels = 0;
    for (std::size_t j = 0; j < h.joints.size(); ++j) {
        const mocapseg::BvhJoint& joint = h.joints[j];
        if (j > 0) check(joint.parent >= 0 && static_cast<std::size_t>(joint.parent) < j, "a parent after its child");
        check(joint.offset.allFinite(), "a non-finite offset");
        if (!joint.channels.empty()) {
            check(joint.first_channel == channels, "channels that are not back to back in file order");
            channels += static_cast<int>(joint.channels.size());
        }
    }
    check(channels == h.channel_count && channels > 0, "channel_count is not the sum of the joints' channels");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemoryFile file(data, size);
    fuzz::expect_only_mocapseg_errors([&] {
        std::vector<std::vector<double>> lines;
        {
            mocapseg::BvhReader reader(file.path());
            check_hierarchy(reader.hierarchy());
            fuzz::check(reader.frame_count() > 0 && reader.frame_time() > 0.0 && std::isfinite(reader.frame_time()),
                        "a frame count or frame time that is not positive");
            std::vector<double> values;
            while (reader.next(values)) {
                fuzz::check(values.size() == static_cast<std::size_t>(reader.hierarchy().channel_count),
                            "a motion line of the wrong length");
                for (const double value : values) fuzz::check(std::isfinite(value), "a non-finite motion value");
                lines.push_back(values);
            }
            fuzz::check(static_cast<long>(lines.size()) == reader.frame_count(), "not as many motion lines as declared");
        }
        const mocapseg::BvhMotion motion = mocapseg::read_bvh(file.path());
        fuzz::check(motion.values.rows() == static_cast<Eigen::Index>(lines.size()), "read_bvh and BvhReader disagree on frames");
        for (std::size_t f = 0; f < lines.size(); ++f)
            for (std::size_t c = 0; c < lines[f].size(); ++c)
                fuzz::check(motion.values(static_cast<Eigen::Index>(f), static_cast<Eigen::Index>(c)) == lines[f][c],
                            "read_bvh and BvhReader disagree on a value");
        const mocapseg::BvhJointMap map = mocapseg::builtin_bvh_joint_map(motion.hierarchy, "fuzz.bvh");
        const auto features = mocapseg::FeatureExtractor::for_bvh(motion.hierarchy, map);
        const Eigen::MatrixXd x = features.extract_all(motion.values);
        fuzz::check(x.allFinite(), "non-finite features from finite motion values");
    });
    return 0;
}
