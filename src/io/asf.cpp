// SPDX-License-Identifier: MIT
#include "mocapseg/io/asf.hpp"

#include "mocapseg/error.hpp"
#include "detail/paths.hpp"
#include "base/line_reader.hpp"
#include "base/memory_stream.hpp"
#include "detail/text_scan.hpp"

#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <unordered_map>
#include <vector>

namespace mocapseg {
namespace {

using text::equals_ignoring_case;
using text::next_token;
using text::in_quotes;

enum class Section { none, units, documentation, root, bonedata, hierarchy };

std::optional<Dof> dof_from_name(std::string_view name) {
    static constexpr std::array<std::pair<std::string_view, Dof>, 7> names = {{
        {"tx", Dof::tx}, {"ty", Dof::ty}, {"tz", Dof::tz},
        {"rx", Dof::rx}, {"ry", Dof::ry}, {"rz", Dof::rz}, {"l", Dof::l},
    }};
    // Case-insensitive because `:root order` writes them in capitals (TX TY TZ RX RY RZ).
    for (const auto& [dof_name, dof] : names)
        if (equals_ignoring_case(dof_name, name)) return dof;
    return std::nullopt;
}

/// `order` in capitals when it is a permutation of XYZ, else nullopt.
std::optional<std::string> axis_order(std::string_view order) {
    std::string upper(order);
    for (char& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const bool permutation = upper.size() == 3 && upper.find('X') != std::string::npos &&
                             upper.find('Y') != std::string::npos && upper.find('Z') != std::string::npos;
    if (!permutation) return std::nullopt;
    return upper;
}

/// Parses ASF text line by line; each section keyword switches how the following lines are read.
class AsfParser {
public:
    AsfParser(std::istream& in, const std::string& source) : lines_(in, source), source_(source) {
        Bone root;
        root.name = "root";
        skeleton_.bones.push_back(root);
        bone_index_.emplace(root.name, 0);
    }

    Skeleton parse() {
        std::string_view line;
        while (lines_.next(line)) {
            line_ = lines_.line_number();
            line = text::trim(line.substr(0, line.find('#')));
            if (line.empty()) continue;
            if (line.front() == ':')
                start_section(line);
            else
                section_line(line);
        }
        if (line_ == 0) throw Error(source_, 1, "file is empty; expected an ASF skeleton");
        if (bone_) fail("end of file inside bone " + in_quotes(bone_->name) + "; expected 'end'");
        if (hierarchy_open_) fail("end of file inside :hierarchy; expected 'end'");
        if (!saw_bonedata_) fail("end of file without a :bonedata section");
        check_hierarchy();
        return std::move(skeleton_);
    }

private:
    [[noreturn]] void fail(const std::string& message) const { throw Error(source_, line_, message); }

    double number(std::string_view& rest, const std::string& what) {
        const std::string_view token = next_token(rest);
        const std::optional<double> value = text::to_finite_double(token);
        if (!value) fail("expected a number for " + what + ", found " + in_quotes(token));
        return *value;
    }

    Eigen::Vector3d vector3(std::string_view& rest, const std::string& what) {
        Eigen::Vector3d v;
        for (int i = 0; i < 3; ++i) v[i] = number(rest, what);
        return v;
    }

    std::string order(std::string_view& rest, const std::string& what) {
        const std::string_view token = next_token(rest);
        const std::optional<std::string> value = axis_order(token);
        if (!value) fail("expected an axis order such as XYZ for " + what + ", found " + in_quotes(token));
        return *value;
    }

    std::vector<Dof> dofs(std::string_view rest) {
        std::vector<Dof> result;
        for (std::string_view token = next_token(rest); !token.empty(); token = next_token(rest)) {
            const std::optional<Dof> dof = dof_from_name(token);
            if (!dof) fail("expected a dof name (tx ty tz rx ry rz l), found " + in_quotes(token));
            result.push_back(*dof);
        }
        return result;
    }

    void expect_end_of_line(std::string_view rest, const std::string& what) {
        const std::string_view extra = next_token(rest);
        if (!extra.empty()) fail("expected nothing more after " + what + ", found " + in_quotes(extra));
    }

    void start_section(std::string_view line) {
        const std::string_view keyword = next_token(line);
        if (bone_) fail("expected 'end' of bone " + in_quotes(bone_->name) + ", found " + in_quotes(keyword));
        if (hierarchy_open_) fail("expected 'end' of :hierarchy, found " + in_quotes(keyword));
        const std::string rest(text::trim(line));
        if (keyword == ":version") {
            skeleton_.version = rest;
            section_ = Section::none;
        } else if (keyword == ":name") {
            skeleton_.name = rest;
            section_ = Section::none;
        } else if (keyword == ":units") {
            section_ = Section::units;
            units_line(rest);
        } else if (keyword == ":documentation") {
            section_ = Section::documentation;
        } else if (keyword == ":root") {
            section_ = Section::root;
        } else if (keyword == ":bonedata") {
            section_ = Section::bonedata;
            saw_bonedata_ = true;
        } else if (keyword == ":hierarchy") {
            section_ = Section::hierarchy;
            hierarchy_line_ = line_;
        } else {
            fail("expected a section keyword (:version :name :units :documentation :root :bonedata "
                 ":hierarchy), found " + in_quotes(keyword));
        }
    }

    void section_line(std::string_view line) {
        switch (section_) {
            case Section::none:
                fail("expected a section keyword such as :bonedata, found " + in_quotes(next_token(line)));
            case Section::units: units_line(line); return;
            case Section::documentation: return;  // free text
            case Section::root: root_line(line); return;
            case Section::bonedata: bonedata_line(line); return;
            case Section::hierarchy: hierarchy_line(line); return;
        }
    }

    void units_line(std::string_view line) {
        for (std::string_view key = next_token(line); !key.empty(); key = next_token(line)) {
            if (key == "mass") {
                skeleton_.mass = number(line, "mass");
            } else if (key == "length") {
                skeleton_.length = number(line, "length");
            } else if (key == "angle") {
                const std::string_view unit = next_token(line);
                if (equals_ignoring_case(unit, "deg"))
                    skeleton_.degrees = true;
                else if (equals_ignoring_case(unit, "rad"))
                    skeleton_.degrees = false;
                else
                    fail("expected angle unit deg or rad, found " + in_quotes(unit));
            } else {
                fail("expected a unit (mass length angle), found " + in_quotes(key));
            }
        }
    }

    void root_line(std::string_view line) {
        const std::string_view key = next_token(line);
        Bone& root = skeleton_.bones.front();
        if (key == "order") {
            root.dofs = dofs(line);
            return;
        }
        if (key == "axis")
            root.axis_order = order(line, "the root axis");
        else if (key == "position")
            skeleton_.root_position = vector3(line, "the root position");
        else if (key == "orientation")
            skeleton_.root_orientation = vector3(line, "the root orientation");
        else
            fail("expected a root keyword (order axis position orientation), found " + in_quotes(key));
        expect_end_of_line(line, "root " + std::string(key));
    }

    void bonedata_line(std::string_view line) {
        // A limits entry may continue over the following lines, one "(min max)" per line.
        if (line.front() == '(' && in_limits_) {
            limits(line);
            return;
        }
        in_limits_ = false;
        const std::string_view keyword = next_token(line);
        if (keyword == "begin") {
            if (bone_) fail("expected 'end' of bone " + in_quotes(bone_->name) + ", found 'begin'");
            bone_.emplace();
            expect_end_of_line(line, "begin");
        } else if (keyword == "end") {
            if (!bone_) fail("expected 'begin' of a bone, found 'end'");
            expect_end_of_line(line, "end");
            finish_bone();
        } else if (!bone_) {
            fail("expected 'begin' of a bone, found " + in_quotes(keyword));
        } else {
            bone_line(keyword, line);
        }
    }

    void bone_line(std::string_view keyword, std::string_view rest) {
        Bone& bone = *bone_;
        if (keyword == "id") {
            const std::string_view token = next_token(rest);
            const std::optional<long> id = text::to_long(token);
            if (!id) fail("expected an integer bone id, found " + in_quotes(token));
            bone.id = static_cast<int>(*id);
        } else if (keyword == "name") {
            const std::string_view name = next_token(rest);
            if (name.empty()) fail("expected a bone name, found nothing");
            if (bone_index_.count(std::string(name)) > 0) fail("duplicate bone name " + in_quotes(name));
            bone.name = name;
        } else if (keyword == "direction") {
            bone.direction = vector3(rest, "direction");
        } else if (keyword == "length") {
            bone.length = number(rest, "length");
        } else if (keyword == "axis") {
            bone.axis = vector3(rest, "axis");
            bone.axis_order = order(rest, "axis");
        } else if (keyword == "dof") {
            bone.dofs = dofs(rest);
            return;
        } else if (keyword == "limits") {
            bone.limits.clear();
            limits_line_ = line_;
            in_limits_ = true;
            limits(rest);
            return;
        } else {
            fail("expected a bone keyword (id name direction length axis dof limits), found " + in_quotes(keyword));
        }
        expect_end_of_line(rest, std::string(keyword));
    }

    /// Appends each "(min max)" of `rest` to the open bone's limits; infinite bounds are allowed.
    void limits(std::string_view rest) {
        for (rest = text::trim(rest); !rest.empty(); rest = text::trim(rest)) {
            if (rest.front() != '(') fail("expected a limit (min max), found " + in_quotes(next_token(rest)));
            const std::size_t close = rest.find(')');
            if (close == std::string_view::npos) fail("expected ')' closing the limit " + in_quotes(rest));
            std::string_view inner = rest.substr(1, close - 1);
            rest.remove_prefix(close + 1);
            double bounds[2] = {0.0, 0.0};
            for (double& bound : bounds) {
                const std::string_view token = next_token(inner);
                const std::optional<double> value = text::to_double(token);
                if (!value || std::isnan(*value)) fail("expected a number in limits, found " + in_quotes(token));
                bound = *value;
            }
            expect_end_of_line(inner, "the two numbers of a limit");
            if (bounds[0] > bounds[1]) fail("expected limit min <= max, found (" + std::to_string(bounds[0]) +
                                            " " + std::to_string(bounds[1]) + ")");
            bone_->limits.emplace_back(bounds[0], bounds[1]);
        }
    }

    void finish_bone() {
        Bone& bone = *bone_;
        if (bone.name.empty()) fail("expected a 'name' in the bone that ends here, found none");
        if (!bone.limits.empty() && bone.limits.size() != bone.dofs.size())
            throw Error(source_, limits_line_,
                        "expected one limit per dof of bone " + in_quotes(bone.name) + " (" +
                            std::to_string(bone.dofs.size()) + "), found " + std::to_string(bone.limits.size()));
        bone_index_.emplace(bone.name, static_cast<int>(skeleton_.bones.size()));
        skeleton_.bones.push_back(std::move(bone));
        bone_.reset();
    }

    int known_bone(std::string_view name) {
        const auto found = bone_index_.find(std::string(name));
        if (found == bone_index_.end()) fail("expected a bone of :bonedata in the hierarchy, found " + in_quotes(name));
        return found->second;
    }

    void hierarchy_line(std::string_view line) {
        const std::string_view first = next_token(line);
        if (first == "begin") {
            if (hierarchy_open_) fail("expected 'end' of :hierarchy, found 'begin'");
            hierarchy_open_ = true;
            expect_end_of_line(line, "begin");
            return;
        }
        if (first == "end") {
            if (!hierarchy_open_) fail("expected 'begin' of :hierarchy, found 'end'");
            hierarchy_open_ = false;
            expect_end_of_line(line, "end");
            return;
        }
        if (!hierarchy_open_) fail("expected 'begin' of :hierarchy, found " + in_quotes(first));
        const int parent = known_bone(first);
        for (std::string_view name = next_token(line); !name.empty(); name = next_token(line)) {
            const int child = known_bone(name);
            Bone& bone = skeleton_.bones[static_cast<std::size_t>(child)];
            if (child == 0) fail("expected a child bone, found the root");
            if (child == parent)
                fail("expected a child other than its parent, found " + in_quotes(name) + " under itself");
            if (bone.parent >= 0)
                fail("expected one parent per bone, found " + in_quotes(name) + " under " +
                     in_quotes(skeleton_.bones[static_cast<std::size_t>(bone.parent)].name) + " already");
            bone.parent = parent;
            skeleton_.bones[static_cast<std::size_t>(parent)].children.push_back(child);
        }
    }

    /// Every bone must hang below the root: no orphans (left out of :hierarchy) and no cycles.
    /// One pass from the root over the children lists, so that a deep chain stays linear: a bone
    /// with a parent that the root does not reach hangs in a cycle (or below one).
    void check_hierarchy() const {
        const long line = hierarchy_line_ > 0 ? hierarchy_line_ : line_;
        const std::vector<Bone>& bones = skeleton_.bones;
        std::vector<bool> reached(bones.size(), false);
        std::vector<int> pending{0};
        reached[0] = true;
        while (!pending.empty()) {
            const int bone = pending.back();
            pending.pop_back();
            for (const int child : bones[static_cast<std::size_t>(bone)].children)
                if (!reached[static_cast<std::size_t>(child)]) {
                    reached[static_cast<std::size_t>(child)] = true;
                    pending.push_back(child);
                }
        }
        for (std::size_t b = 1; b < bones.size(); ++b) {
            if (bones[b].parent < 0)
                throw Error(source_, line,
                            "expected every bone in :hierarchy, found no parent for " + in_quotes(bones[b].name));
            if (!reached[b])
                throw Error(source_, line, "expected a tree below root, found a cycle through " + in_quotes(bones[b].name));
        }
    }

    base::LineReader lines_;
    const std::string& source_;
    long line_ = 0;
    Section section_ = Section::none;
    Skeleton skeleton_;
    std::unordered_map<std::string, int> bone_index_;   // name -> index in skeleton_.bones
    std::optional<Bone> bone_;    // the bone between 'begin' and 'end'
    bool in_limits_ = false;      // the previous line of the bone was (part of) its limits
    long limits_line_ = 0;        // where the open bone's limits start, for the count check
    bool saw_bonedata_ = false;
    bool hierarchy_open_ = false;
    long hierarchy_line_ = 0;     // the :hierarchy keyword's line; 0 if none yet
};

}  // namespace

Skeleton parse_asf(std::istream& in, const std::string& source_name) {
    return AsfParser(in, source_name).parse();
}

Skeleton parse_asf(std::string_view text, const std::string& source_name) {
    base::MemoryStream in(text);
    return parse_asf(in, source_name);
}

Skeleton read_asf(const std::string& path) {
    detail::require_not_directory(path, "ASF file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(path, std::string("cannot open ASF file: ") + std::strerror(errno));
    return parse_asf(in, path);
}

namespace {

namespace fs = std::filesystem;

// CMU names trials SS_TT.amc after the subject's SS.asf, in the same folder.
fs::path subject_skeleton(const fs::path& amc) {
    const std::string stem = amc.stem().string();
    return (amc.has_parent_path() ? amc.parent_path() : fs::path(".")) / (stem.substr(0, stem.find('_')) + ".asf");
}

}  // namespace

std::string choose_skeleton(const std::string& amc_path, const std::vector<std::string>& folder_files) {
    const fs::path subject = subject_skeleton(amc_path);
    std::vector<std::string> candidates;
    for (const std::string& file : folder_files) {
        const std::string name = fs::path(file).filename().string();
        if (name == subject.filename().string()) return subject.string();
        if (detail::lowercase_extension(name) == ".asf") candidates.push_back(name);
    }
    if (candidates.size() == 1) return (subject.parent_path() / candidates.front()).string();
    throw Error(amc_path, candidates.empty() ? "no skeleton found: expected " + subject.string() +
                                                   " or one .asf file in that folder; name one with option 'asf'"
                                             : "several .asf files beside it and none named " + subject.filename().string() +
                                                   "; name one with option 'asf'");
}

std::string find_skeleton(const std::string& amc_path) {
    const fs::path subject = subject_skeleton(amc_path);
    std::error_code ec;
    if (fs::is_regular_file(subject, ec)) return subject.string();   // the usual case, without listing the folder
    std::vector<std::string> files;
    for (fs::directory_iterator it(subject.parent_path(), ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec)) files.push_back(it->path().filename().string());
    return choose_skeleton(amc_path, files);
}

}  // namespace mocapseg
