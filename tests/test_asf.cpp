// SPDX-License-Identifier: MIT
// Tests of the ASF skeleton reader: a hand-written skeleton checked field by field, line endings,
// every malformed-input error with its file:line, and the real CMU subject-86 skeleton.
#include "mocapseg/io/asf.hpp"
#include "mocapseg/error.hpp"
#include "test_support.hpp"

#include <chrono>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

using mocapseg::Dof;
using mocapseg::Skeleton;
using Limits = std::vector<std::pair<double, double>>;

namespace {

Skeleton parse(const std::string& text, const std::string& name = "bad.asf") {
    std::istringstream in(text);
    return mocapseg::parse_asf(in, name);
}

// A small valid skeleton; the error tests below each break one numbered line of it.
const std::vector<std::string> base_lines = {
    ":units",                     // 1
    "  angle deg",                // 2
    ":root",                      // 3
    "  order TX TY TZ RX RY RZ",  // 4
    ":bonedata",                  // 5
    "  begin",                    // 6
    "    id 1",                   // 7
    "    name femur",             // 8
    "    direction 0 -1 0",       // 9
    "    length 7.5",             // 10
    "    axis 0 0 20 XYZ",        // 11
    "    dof rx ry rz",           // 12
    "    limits (-160 20)",       // 13
    "           (-70 70)",        // 14
    "           (-60 70)",        // 15
    "  end",                      // 16
    "  begin",                    // 17
    "    id 2",                   // 18
    "    name tibia",             // 19
    "    dof rx",                 // 20
    "  end",                      // 21
    ":hierarchy",                 // 22
    "  begin",                    // 23
    "    root femur",             // 24
    "    femur tibia",            // 25
    "  end",                      // 26
};

/// The base skeleton with its 1-based line `number` replaced by `replacement`.
std::string base_with(std::size_t number, const std::string& replacement) {
    return test_support::with_line(base_lines, number, replacement);
}

/// The first `count` lines of the base skeleton.
std::string base_head(std::size_t count) { return test_support::first_lines(base_lines, count); }

void require_same(const Skeleton& a, const Skeleton& b) {
    REQUIRE(a.name == b.name);
    REQUIRE(a.version == b.version);
    REQUIRE(a.mass == b.mass);
    REQUIRE(a.length == b.length);
    REQUIRE(a.degrees == b.degrees);
    REQUIRE(a.root_position == b.root_position);
    REQUIRE(a.root_orientation == b.root_orientation);
    REQUIRE(a.bones.size() == b.bones.size());
    for (std::size_t i = 0; i < a.bones.size(); ++i) {
        const mocapseg::Bone& x = a.bones[i];
        const mocapseg::Bone& y = b.bones[i];
        REQUIRE(x.id == y.id);
        REQUIRE(x.name == y.name);
        REQUIRE(x.direction == y.direction);
        REQUIRE(x.length == y.length);
        REQUIRE(x.axis == y.axis);
        REQUIRE(x.axis_order == y.axis_order);
        REQUIRE(x.dofs == y.dofs);
        REQUIRE(x.limits == y.limits);
        REQUIRE(x.parent == y.parent);
        REQUIRE(x.children == y.children);
    }
}

}  // namespace

TEST_CASE("tiny.asf: header, units and root") {
    const Skeleton s = mocapseg::read_asf(test_support::test_data("tiny.asf"));
    CHECK(s.name == "TINY");
    CHECK(s.version == "1.10");
    CHECK(s.mass == 2.0);
    CHECK(s.length == 0.5);
    CHECK(s.degrees);
    CHECK(s.root_position == Eigen::Vector3d(1, 2, 3));
    CHECK(s.root_orientation == Eigen::Vector3d(10, 20, -30));
    REQUIRE(s.bones.size() == 5);
    const mocapseg::Bone& root = s.bones[0];
    CHECK(root.name == "root");
    CHECK(root.id == 0);
    CHECK(root.dofs == std::vector<Dof>{Dof::tx, Dof::ty, Dof::tz, Dof::rz, Dof::ry, Dof::rx});
    CHECK(root.axis_order == "ZYX");
    CHECK(root.limits.empty());
    CHECK(root.parent == -1);
}

TEST_CASE("tiny.asf: bones in file order with their fields") {
    const Skeleton s = mocapseg::read_asf(test_support::test_data("tiny.asf"));
    REQUIRE(s.bones.size() == 5);
    const mocapseg::Bone& hip = s.bones[1];
    CHECK(hip.id == 1);
    CHECK(hip.name == "hip");
    CHECK(hip.direction == Eigen::Vector3d(0, -1, 0));
    CHECK(hip.length == 2.5);
    CHECK(hip.axis == Eigen::Vector3d(0, 0, 20));
    CHECK(hip.axis_order == "XYZ");
    CHECK(hip.dofs.empty());
    CHECK(hip.limits.empty());

    const mocapseg::Bone& femur = s.bones[2];
    CHECK(femur.id == 2);
    CHECK(femur.name == "femur");  // the trailing comment is not part of the name
    CHECK(femur.direction == Eigen::Vector3d(0.6, -0.8, 0));
    CHECK(femur.length == 7.5);
    CHECK(femur.dofs == std::vector<Dof>{Dof::rx, Dof::ry, Dof::rz});
    CHECK(femur.limits == Limits{{-160.0, 20.0}, {-70.0, 70.0}, {-60.0, 70.0}});

    const mocapseg::Bone& tibia = s.bones[3];
    CHECK(tibia.length == 8.0);
    CHECK(tibia.axis_order == "ZYX");
    CHECK(tibia.dofs == std::vector<Dof>{Dof::rx});
    CHECK(tibia.limits == Limits{{-10.0, 170.0}});

    const mocapseg::Bone& spine = s.bones[4];
    CHECK(spine.length == 3.0);
    CHECK(spine.axis == Eigen::Vector3d(-90, 7.5e-16, 0));
    CHECK(spine.dofs == std::vector<Dof>{Dof::rz, Dof::rx});
    const double inf = std::numeric_limits<double>::infinity();
    CHECK(spine.limits == Limits{{-inf, inf}, {-30.0, 30.0}});
}

TEST_CASE("tiny.asf: hierarchy gives parents and children") {
    const Skeleton s = mocapseg::read_asf(test_support::test_data("tiny.asf"));
    REQUIRE(s.bones.size() == 5);
    std::vector<int> parents;
    for (const mocapseg::Bone& bone : s.bones) parents.push_back(bone.parent);
    CHECK(parents == std::vector<int>{-1, 0, 1, 2, 0});
    CHECK(s.bones[0].children == std::vector<int>{1, 4});
    CHECK(s.bones[1].children == std::vector<int>{2});
    CHECK(s.bones[2].children == std::vector<int>{3});
    CHECK(s.bones[3].children.empty());
    CHECK(s.bones[4].children.empty());
    CHECK(s.find("root") == 0);
    CHECK(s.find("tibia") == 3);
    CHECK(s.find("fibula") == -1);
}

TEST_CASE("rotation_axis maps rotational dofs to x, y, z and others to -1") {
    CHECK(mocapseg::rotation_axis(Dof::rx) == 0);
    CHECK(mocapseg::rotation_axis(Dof::ry) == 1);
    CHECK(mocapseg::rotation_axis(Dof::rz) == 2);
    CHECK(mocapseg::rotation_axis(Dof::tx) == -1);
    CHECK(mocapseg::rotation_axis(Dof::tz) == -1);
    CHECK(mocapseg::rotation_axis(Dof::l) == -1);
}

TEST_CASE("CRLF and LF versions of an ASF file give the same skeleton") {
    const std::string lf = test_support::read_text(test_support::test_data("tiny.asf"));
    REQUIRE(lf.find('\r') == std::string::npos);
    const Skeleton from_lf = parse(lf, "tiny.asf");
    const Skeleton from_crlf = parse(test_support::to_crlf(lf), "tiny_crlf.asf");
    require_same(from_lf, from_crlf);
    require_same(from_lf, mocapseg::read_asf(test_support::test_data("tiny.asf")));
}

TEST_CASE("the base skeleton of the error tests is valid") {
    const Skeleton s = parse(base_with(0, ""));
    REQUIRE(s.bones.size() == 3);
    CHECK(s.bones[0].dofs == std::vector<Dof>{Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz});
    CHECK(s.bones[2].parent == 1);
}

TEST_CASE("angle rad sets degrees to false") {
    CHECK_FALSE(parse(base_with(2, "  angle rad")).degrees);
    CHECK(parse(base_with(2, "  angle deg")).degrees);
}

TEST_CASE("ASF errors name the file and line") {
    using Catch::Contains;
    SECTION("missing file") {
        REQUIRE_THROWS_WITH(mocapseg::read_asf("/nonexistent/missing.asf"), Contains("/nonexistent/missing.asf"));
    }
    SECTION("empty file") {
        REQUIRE_THROWS_AS(parse(""), mocapseg::Error);
        REQUIRE_THROWS_WITH(parse(""), Contains("bad.asf:1:") && Contains("empty"));
    }
    SECTION("unknown keyword inside a bone") {
        REQUIRE_THROWS_WITH(parse(base_with(10, "    lenght 7.5")), Contains("bad.asf:10:") && Contains("'lenght'"));
    }
    SECTION("bad number") {
        REQUIRE_THROWS_WITH(parse(base_with(10, "    length 7.5x")), Contains("bad.asf:10:") && Contains("'7.5x'"));
        REQUIRE_THROWS_WITH(parse(base_with(9, "    direction 0 -1")), Contains("bad.asf:9:") && Contains("nothing"));
        REQUIRE_THROWS_WITH(parse(base_with(9, "    direction 0 nan 0")), Contains("bad.asf:9:") && Contains("'nan'"));
    }
    SECTION("unknown dof name") {
        REQUIRE_THROWS_WITH(parse(base_with(12, "    dof rx rw rz")), Contains("bad.asf:12:") && Contains("'rw'"));
        REQUIRE_THROWS_WITH(parse(base_with(4, "  order TX TY TZ RX RY RQ")),
                            Contains("bad.asf:4:") && Contains("'RQ'"));
    }
    SECTION("limits count differs from dof count") {
        // Two limits for three dofs: reported where the limits begin.
        REQUIRE_THROWS_WITH(parse(base_with(15, "")), Contains("bad.asf:13:") && Contains("femur"));
        REQUIRE_THROWS_WITH(parse(base_with(15, "           (-60 70) (0 1)")), Contains("bad.asf:13:"));
    }
    SECTION("malformed limits") {
        REQUIRE_THROWS_WITH(parse(base_with(14, "           (-70 70")), Contains("bad.asf:14:"));
        REQUIRE_THROWS_WITH(parse(base_with(14, "           (70 -70)")), Contains("bad.asf:14:"));
        REQUIRE_THROWS_WITH(parse(base_with(14, "           (-70 70 1)")), Contains("bad.asf:14:"));
    }
    SECTION("hierarchy naming an unknown bone") {
        REQUIRE_THROWS_WITH(parse(base_with(25, "    femur fibula")), Contains("bad.asf:25:") && Contains("'fibula'"));
        REQUIRE_THROWS_WITH(parse(base_with(25, "    fibula tibia")), Contains("bad.asf:25:") && Contains("'fibula'"));
    }
    SECTION("duplicate bone name") {
        REQUIRE_THROWS_WITH(parse(base_with(19, "    name femur")), Contains("bad.asf:19:") && Contains("duplicate"));
        REQUIRE_THROWS_WITH(parse(base_with(19, "    name root")), Contains("bad.asf:19:"));
    }
    SECTION("missing :bonedata") {
        REQUIRE_THROWS_WITH(parse(base_head(4)), Contains("bad.asf:4:") && Contains(":bonedata"));
    }
    SECTION("bone not closed by end") {
        REQUIRE_THROWS_WITH(parse(base_with(16, "")), Contains("bad.asf:17:") && Contains("'end'"));
        REQUIRE_THROWS_WITH(parse(base_head(20)), Contains("bad.asf:20:") && Contains("'end'"));
    }
    SECTION("bone left out of the hierarchy, or with two parents") {
        REQUIRE_THROWS_WITH(parse(base_with(25, "")), Contains("bad.asf:22:") && Contains("'tibia'"));
        REQUIRE_THROWS_WITH(parse(base_with(25, "    root tibia femur")),
                            Contains("bad.asf:25:") && Contains("'femur'"));
    }
    SECTION("other malformed lines") {
        REQUIRE_THROWS_WITH(parse(base_with(2, "  angle grad")), Contains("bad.asf:2:") && Contains("'grad'"));
        REQUIRE_THROWS_WITH(parse(base_with(5, ":bones")), Contains("bad.asf:5:") && Contains("':bones'"));
        REQUIRE_THROWS_WITH(parse(base_with(11, "    axis 0 0 20 XXY")), Contains("bad.asf:11:") && Contains("'XXY'"));
        REQUIRE_THROWS_WITH(parse(base_with(18, "    id two")), Contains("bad.asf:18:") && Contains("'two'"));
        REQUIRE_THROWS_WITH(parse("order TX\n"), Contains("bad.asf:1:"));
    }
    SECTION("CRLF line endings keep the line numbers") {
        REQUIRE_THROWS_WITH(parse(test_support::to_crlf(base_with(12, "    dof rx rw rz"))),
                            Contains("bad.asf:12:") && Contains("'rw'"));
    }
}

TEST_CASE("CMU 86.asf") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const Skeleton s = mocapseg::read_asf(test_support::cmu_data("86.asf"));
    REQUIRE(s.bones.size() == 31);
    CHECK(s.name == "VICON");
    CHECK(s.length == 0.45);
    CHECK(s.degrees);
    CHECK(s.bones[0].dofs == std::vector<Dof>{Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz});

    const int rradius = s.find("rradius");
    REQUIRE(rradius > 0);
    CHECK(s.bones[static_cast<std::size_t>(rradius)].dofs == std::vector<Dof>{Dof::rx});

    const int lfemur = s.find("lfemur");
    REQUIRE(lfemur == 2);
    const mocapseg::Bone& femur = s.bones[2];
    CHECK(femur.id == 2);
    CHECK(femur.dofs == std::vector<Dof>{Dof::rx, Dof::ry, Dof::rz});
    CHECK(femur.limits == Limits{{-160.0, 20.0}, {-70.0, 70.0}, {-60.0, 70.0}});
    CHECK(femur.direction == Eigen::Vector3d(0.34202, -0.939693, 0));
    CHECK(femur.length == 7.95556);
    CHECK(femur.axis == Eigen::Vector3d(0, 0, 20));

    CHECK(s.bones[static_cast<std::size_t>(s.find("lhipjoint"))].dofs.empty());
    const int rtibia = s.find("rtibia");
    REQUIRE(rtibia > 0);
    CHECK(s.bones[static_cast<std::size_t>(rtibia)].parent == s.find("rfemur"));
    const int thorax = s.find("thorax");
    CHECK(s.bones[static_cast<std::size_t>(thorax)].children ==
          std::vector<int>{s.find("lowerneck"), s.find("lclavicle"), s.find("rclavicle")});
    CHECK(s.bones[0].children == std::vector<int>{s.find("lhipjoint"), s.find("rhipjoint"), s.find("lowerback")});
}

namespace {

// An ASF of `bones` bones b1..bN in one chain below root (each bone's own hierarchy line), with
// the last bone's parent replaced by `last_parent` when given.
std::string chain_asf(int bones, const std::string& last_parent = "") {
    std::string text = ":bonedata\n";
    for (int b = 1; b <= bones; ++b) text += "begin\nid " + std::to_string(b) + "\nname b" + std::to_string(b) + "\nend\n";
    text += ":hierarchy\nbegin\n";
    for (int b = 1; b <= bones; ++b) {
        const std::string parent = b == 1 ? "root" : b == bones && !last_parent.empty() ? last_parent : "b" + std::to_string(b - 1);
        text += parent + " b" + std::to_string(b) + "\n";
    }
    return text + "end\n";
}

double seconds_to_parse(const std::string& text, Skeleton& skeleton) {
    const auto start = std::chrono::steady_clock::now();
    std::istringstream in(text);
    skeleton = mocapseg::parse_asf(in, "chain.asf");
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

TEST_CASE("ASF parsing is linear in the bones: a 100,000-bone chain in well under a second") {
    // Before: 13.8 s for 30,000 bones (a linear search per name, an ancestor walk per bone).
    for (const int bones : {30000, 100000}) {
        INFO(bones << " bones");
        Skeleton skeleton;
        CHECK(seconds_to_parse(chain_asf(bones), skeleton) < 1.0 * test_support::sanitizer_slowdown);
        REQUIRE(skeleton.bones.size() == static_cast<std::size_t>(bones) + 1);
        CHECK(skeleton.bones.back().name == "b" + std::to_string(bones));
        CHECK(skeleton.bones.back().parent == bones - 1);
        CHECK(skeleton.bones[1].parent == 0);
        CHECK(skeleton.bones[static_cast<std::size_t>(bones) - 1].children == std::vector<int>{bones});
    }
    // The one-pass check still finds a cycle at the end of a long chain, and an orphan.
    std::string cycle = chain_asf(30000);
    cycle.replace(cycle.find("\nroot b1\n"), 9, "\nb3 b1\n");   // b1 -> b2 -> b3 -> b1, all below hang from it
    std::istringstream in(cycle);
    CHECK_THROWS_WITH(mocapseg::parse_asf(in, "chain.asf"), Catch::Contains("chain.asf:") &&
                                                                 Catch::Contains("expected a tree below root, found a cycle through 'b1'"));
    std::string orphan = chain_asf(30000);
    orphan.replace(orphan.find("\nb29999 b30000\n"), 15, "\n");
    std::istringstream orphan_in(orphan);
    CHECK_THROWS_WITH(mocapseg::parse_asf(orphan_in, "chain.asf"), Catch::Contains("found no parent for 'b30000'"));
}

TEST_CASE("an ASF file may start with a UTF-8 byte order mark") {
    const std::string text = test_support::read_text(test_support::test_data("tiny.asf"));
    std::istringstream plain(text), with_bom("\xEF\xBB\xBF" + text);
    const Skeleton a = mocapseg::parse_asf(plain, "plain.asf");
    const Skeleton b = mocapseg::parse_asf(with_bom, "bom.asf");
    REQUIRE(a.bones.size() == b.bones.size());
    CHECK(a.name == b.name);
    for (std::size_t i = 0; i < a.bones.size(); ++i) CHECK(a.bones[i].name == b.bones[i].name);
}
