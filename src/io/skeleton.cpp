// SPDX-License-Identifier: MIT
#include "mocapseg/io/skeleton.hpp"

namespace mocapseg {

int rotation_axis(Dof dof) {
    switch (dof) {
        case Dof::rx: return 0;
        case Dof::ry: return 1;
        case Dof::rz: return 2;
        default: return -1;
    }
}

int Skeleton::find(std::string_view name) const {
    for (std::size_t i = 0; i < bones.size(); ++i)
        if (bones[i].name == name) return static_cast<int>(i);
    return -1;
}

int BvhHierarchy::find(const std::string& name) const {
    for (std::size_t i = 0; i < joints.size(); ++i)
        if (joints[i].name == name) return static_cast<int>(i);
    return -1;
}

}  // namespace mocapseg
