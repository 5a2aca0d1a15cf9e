// SPDX-License-Identifier: MIT
// BVH joint-map reader: any bytes either read into a map of feature joints to BVH joint names or
// fail with mocapseg::Error naming the file.
#include "fuzz_support.hpp"

#include <mocapseg/features/joint_map.hpp>

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const fuzz::MemoryFile file(data, size);
    fuzz::expect_only_mocapseg_errors([&] {
        try {
            const mocapseg::BvhJointMap map = mocapseg::read_bvh_joint_map(file.path());
            fuzz::check(!map.empty(), "an empty joint map without an error");
            for (const auto& [feature, joint] : map) {
                fuzz::check(!feature.empty() && !joint.empty(), "an empty joint name");
                fuzz::check(feature.find_first_of(" \t\r\n#") == std::string::npos &&
                                joint.find_first_of(" \t\r\n#") == std::string::npos,
                            "a joint name with blanks or a comment in it");
            }
        } catch (const mocapseg::Error& e) {
            fuzz::check(e.file() == file.path(), "an error that does not name the joint map file");
            throw;
        }
    });
    return 0;
}
