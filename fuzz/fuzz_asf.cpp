// SPDX-License-Identifier: MIT
// ASF reader: any bytes either parse into a well-formed skeleton or fail with mocapseg::Error. A
// skeleton that parses is also handed to the AMC feature set-up, which trusts its structure.
#include "fuzz_support.hpp"

#include <mocapseg/io/asf.hpp>
#include <mocapseg/features/extractor.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

void check_skeleton(const mocapseg::Skeleton& skeleton) {
    using fuzz::check;
    check(!skeleton.bones.empty() && skeleton.bones[0].name == "root" && skeleton.bones[0].parent == -1,
          "bone 0 is not a parentless root");
    std::set<std::string> names;
    const int count = static_cast<int>(skeleton.bones.size());
    for (int b = 0; b < count; ++b) {
        const mocapseg::Bone& bone = skeleton.bones[static_cast<std::size_t>(b)];
        check(!bone.name.empty() && names.insert(bone.name).second, "empty or duplicate bone name");
        check(skeleton.find(bone.name) == b, "find() does not return the bone's own index");
        check(bone.limits.empty() || bone.limits.size() == bone.dofs.size(), "limits and dofs differ in number");
        for (const auto& [low, high] : bone.limits) check(low <= high, "a limit with min > max");
        check(bone.direction.allFinite() && bone.axis.allFinite() && std::isfinite(bone.length), "a non-finite number");
        if (b > 0) {
            check(bone.parent >= 0 && bone.parent < count && bone.parent != b, "a parent index out of range");
            const std::vector<int>& siblings = skeleton.bones[static_cast<std::size_t>(bone.parent)].children;
            check(std::count(siblings.begin(), siblings.end(), b) == 1, "a bone not once among its parent's children");
        }
        for (const int child : bone.children)
            check(child > 0 && child < count && skeleton.bones[static_cast<std::size_t>(child)].parent == b,
                  "a child whose parent is another bone");
    }
}

// Every bone with dofs as if an AMC frame carried them all.
std::vector<int> bones_with_dofs(const mocapseg::Skeleton& skeleton) {
    std::vector<int> bones;
    for (std::size_t b = 0; b < skeleton.bones.size(); ++b)
        if (!skeleton.bones[b].dofs.empty()) bones.push_back(static_cast<int>(b));
    return bones;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    fuzz::expect_only_mocapseg_errors([&] {
        std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
        const mocapseg::Skeleton skeleton = mocapseg::parse_asf(in, "fuzz.asf");
        check_skeleton(skeleton);
        std::vector<std::string> joints;  // every bone: the extractor must cope with any dof list
        for (const mocapseg::Bone& bone : skeleton.bones) joints.push_back(bone.name);
        const auto features = mocapseg::FeatureExtractor::for_amc(skeleton, bones_with_dofs(skeleton), skeleton.degrees, joints);
        std::size_t values = 0;
        for (const mocapseg::Bone& bone : skeleton.bones) values += bone.dofs.size();
        const std::vector<double> frame(values, 30.0);
        std::vector<double> out(static_cast<std::size_t>(features.dimension()));
        features.extract(frame.data(), out.data());
        for (std::size_t q = 0; q < out.size(); q += 4) {
            const double norm = std::sqrt(out[q] * out[q] + out[q + 1] * out[q + 1] + out[q + 2] * out[q + 2] +
                                          out[q + 3] * out[q + 3]);
            fuzz::check(std::abs(norm - 1.0) < 1e-9 && out[q] >= 0.0, "a feature quaternion that is not unit with w >= 0");
        }
    });
    return 0;
}
