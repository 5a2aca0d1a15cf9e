// SPDX-License-Identifier: MIT
#include "mocapseg/error.hpp"
#include "mocapseg/features/extractor.hpp"

#include "test_support.hpp"

#include <Eigen/Geometry>

#include <array>
#include <cmath>

namespace {

constexpr double kPi = 3.14159265358979323846;
const double kHalfRoot2 = std::sqrt(0.5);

void require_quaternion(const Eigen::Quaterniond& q, double w, double x, double y, double z) {
    CHECK(q.w() == Approx(w).margin(1e-12));
    CHECK(q.x() == Approx(x).margin(1e-12));
    CHECK(q.y() == Approx(y).margin(1e-12));
    CHECK(q.z() == Approx(z).margin(1e-12));
}

void require_quaternion(const double* q, double w, double x, double y, double z) {
    require_quaternion(Eigen::Quaterniond(q[0], q[1], q[2], q[3]), w, x, y, z);
}

Eigen::Vector3d unit_axis(int axis) { return Eigen::Vector3d::Unit(axis); }

/// The documented convention written out with Eigen: R = R_last * ... * R_first.
Eigen::Matrix3d expected_rotation(const std::vector<int>& axes, const std::vector<double>& degrees) {
    Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
    for (std::size_t i = 0; i < axes.size(); ++i)
        r = Eigen::AngleAxisd(degrees[i] * kPi / 180.0, unit_axis(axes[i])).toRotationMatrix() * r;
    return r;
}

mocapseg::Bone bone(const std::string& name, std::vector<mocapseg::Dof> dofs, int parent) {
    mocapseg::Bone b;
    b.name = name;
    b.dofs = std::move(dofs);
    b.parent = parent;
    return b;
}

/// root (6 dofs) then: lowerback (rx ry rz) at 6, lhipjoint (no dofs), rradius (rx) at 9,
/// thorax (rz rx) at 10, lfemur (rx ry rz) at 12, rclavicle (l ry) at 15.
mocapseg::Skeleton hand_built_skeleton() {
    using mocapseg::Dof;
    mocapseg::Skeleton s;
    s.name = "hand";
    s.bones.push_back(bone("root", {Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz}, -1));
    s.bones.push_back(bone("lowerback", {Dof::rx, Dof::ry, Dof::rz}, 0));
    s.bones.push_back(bone("lhipjoint", {}, 0));
    s.bones.push_back(bone("rradius", {Dof::rx}, 1));
    s.bones.push_back(bone("thorax", {Dof::rz, Dof::rx}, 1));
    s.bones.push_back(bone("lfemur", {Dof::rx, Dof::ry, Dof::rz}, 2));
    s.bones.push_back(bone("rclavicle", {Dof::l, Dof::ry}, 4));
    return s;
}

const std::vector<int> kAllBones = {0, 1, 2, 3, 4, 5, 6};

mocapseg::BvhJoint bvh_joint(const std::string& name, int parent, std::vector<mocapseg::BvhChannel> channels,
                             int first_channel) {
    mocapseg::BvhJoint j;
    j.name = name;
    j.parent = parent;
    j.channels = std::move(channels);
    j.first_channel = first_channel;
    return j;
}

/// Hips: 6 channels at 0; LowerBack: Z X Y rotation at 6; RightForeArm: X rotation at 9;
/// Spine: positions only at 10.
mocapseg::BvhHierarchy hand_built_hierarchy() {
    using C = mocapseg::BvhChannel;
    mocapseg::BvhHierarchy h;
    h.joints.push_back(
        bvh_joint("Hips", -1, {C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Yrotation, C::Xrotation}, 0));
    h.joints.push_back(bvh_joint("LowerBack", 0, {C::Zrotation, C::Xrotation, C::Yrotation}, 6));
    h.joints.push_back(bvh_joint("RightForeArm", 1, {C::Xrotation}, 9));
    h.joints.push_back(bvh_joint("Spine", 1, {C::Xposition, C::Yposition, C::Zposition}, 10));
    h.channel_count = 13;
    return h;
}

}  // namespace

TEST_CASE("the default joints are the paper's 14, in order") {
    const std::vector<std::string> expected = {"lowerback", "upperback", "thorax",  "lowerneck", "upperneck",
                                               "head",      "rhumerus",  "rradius", "lhumerus",  "lradius",
                                               "rfemur",    "rtibia",    "lfemur",  "ltibia"};
    REQUIRE(mocapseg::default_joints() == expected);
}

TEST_CASE("90 degrees about each axis gives the hand-written quaternion") {
    const double angle = 90.0;
    require_quaternion(mocapseg::quaternion_from_euler({0}, &angle, true), kHalfRoot2, kHalfRoot2, 0, 0);
    require_quaternion(mocapseg::quaternion_from_euler({1}, &angle, true), kHalfRoot2, 0, kHalfRoot2, 0);
    require_quaternion(mocapseg::quaternion_from_euler({2}, &angle, true), kHalfRoot2, 0, 0, kHalfRoot2);
}

TEST_CASE("angles are applied in listed order about fixed axes") {
    // x first then z: R = Rz(90) Rx(90), q = (1/2, 1/2, 1/2, 1/2) by hand; the other order gives
    // (1/2, 1/2, -1/2, 1/2).
    const double angles[] = {90.0, 90.0};
    require_quaternion(mocapseg::quaternion_from_euler({0, 2}, angles, true), 0.5, 0.5, 0.5, 0.5);
    require_quaternion(mocapseg::quaternion_from_euler({2, 0}, angles, true), 0.5, 0.5, -0.5, 0.5);
}

TEST_CASE("compositions in all six axis orders match products of Eigen rotations") {
    const std::vector<double> degrees = {30.0, -50.0, 110.0};
    std::array<int, 3> order = {0, 1, 2};
    int orders_checked = 0;
    do {
        const std::vector<int> axes(order.begin(), order.end());
        INFO("axes " << axes[0] << axes[1] << axes[2]);
        const Eigen::Quaterniond q = mocapseg::quaternion_from_euler(axes, degrees.data(), true);
        CHECK(q.norm() == Approx(1.0).margin(1e-14));
        CHECK(q.w() >= 0.0);
        CHECK((q.toRotationMatrix() - expected_rotation(axes, degrees)).cwiseAbs().maxCoeff() < 1e-12);
        ++orders_checked;
    } while (std::next_permutation(order.begin(), order.end()));
    REQUIRE(orders_checked == 6);
}

TEST_CASE("quaternions are unit and have w >= 0") {
    for (double a = -720.0; a <= 720.0; a += 37.0) {
        const double angles[] = {a, 0.7 * a + 11.0, -1.3 * a};
        const Eigen::Quaterniond q = mocapseg::quaternion_from_euler({2, 0, 1}, angles, true);
        CHECK(q.norm() == Approx(1.0).margin(1e-14));
        CHECK(q.w() >= 0.0);
    }
    // 270 degrees about x is (cos 135, sin 135, 0, 0) = (-c, c, 0, 0), which flips to (c, -c, 0, 0).
    const double angle = 270.0;
    require_quaternion(mocapseg::quaternion_from_euler({0}, &angle, true), kHalfRoot2, -kHalfRoot2, 0, 0);
}

TEST_CASE("angles may be radians") {
    const double angle = kPi / 2.0;
    require_quaternion(mocapseg::quaternion_from_euler({2}, &angle, false), kHalfRoot2, 0, 0, kHalfRoot2);
    const double small = 0.3;
    require_quaternion(mocapseg::quaternion_from_euler({1}, &small, false), std::cos(0.15), 0, std::sin(0.15), 0);
}

TEST_CASE("no angles is the identity") {
    require_quaternion(mocapseg::quaternion_from_euler({}, nullptr, true), 1, 0, 0, 0);
}

TEST_CASE("quaternion_from_euler rejects an axis outside 0..2") {
    const double angle = 10.0;
    REQUIRE_THROWS_WITH(mocapseg::quaternion_from_euler({3}, &angle, true), Catch::Contains("found 3"));
}

TEST_CASE("for_amc maps each joint to its bone's rotational dofs in the AMC layout") {
    const mocapseg::Skeleton skeleton = hand_built_skeleton();
    const auto extractor = mocapseg::FeatureExtractor::for_amc(
        skeleton, kAllBones, true, {"root", "lowerback", "rradius", "thorax", "rclavicle"});
    REQUIRE(extractor.dimension() == 20);
    const auto& joints = extractor.joints();
    REQUIRE(joints.size() == 5);
    CHECK(joints[0].name == "root");
    CHECK(joints[0].value_index == std::vector<int>{3, 4, 5});   // translations skipped
    CHECK(joints[0].axes == std::vector<int>{0, 1, 2});
    CHECK(joints[1].value_index == std::vector<int>{6, 7, 8});
    CHECK(joints[1].axes == std::vector<int>{0, 1, 2});
    CHECK(joints[2].value_index == std::vector<int>{9});
    CHECK(joints[2].axes == std::vector<int>{0});
    CHECK(joints[3].value_index == std::vector<int>{10, 11});
    CHECK(joints[3].axes == std::vector<int>{2, 0});
    CHECK(joints[4].value_index == std::vector<int>{16});   // the length dof is not a rotation
    CHECK(joints[4].axes == std::vector<int>{1});
}

TEST_CASE("for_amc extracts hand-computed quaternions, ignoring translations") {
    const mocapseg::Skeleton skeleton = hand_built_skeleton();
    const auto extractor =
        mocapseg::FeatureExtractor::for_amc(skeleton, kAllBones, true, {"root", "rradius", "thorax"});
    //                          tx     ty    tz    rx  ry  rz  lowerback   rradius thorax(rz rx) lfemur   rcl
    const double frame[17] = {1e3, -2e3, 5e2, 90, 90, 0, 1, 2, 3, 90, 90, 90, 4, 5, 6, 7, 8};
    double out[12];
    extractor.extract(frame, out);
    require_quaternion(out, 0.5, 0.5, 0.5, -0.5);                // rx then ry: Ry(90) Rx(90)
    require_quaternion(out + 4, kHalfRoot2, kHalfRoot2, 0, 0);   // only rx, 90 degrees
    require_quaternion(out + 8, 0.5, 0.5, -0.5, 0.5);            // rz then rx: Rx(90) Rz(90)
}

TEST_CASE("extract_all gives one row per frame") {
    const mocapseg::Skeleton skeleton = hand_built_skeleton();
    const auto extractor = mocapseg::FeatureExtractor::for_amc(skeleton, kAllBones, true, {"rradius", "lfemur"});
    Eigen::MatrixXd frames = Eigen::MatrixXd::Zero(3, 17);
    frames(1, 9) = 90.0;    // rradius rx
    frames(2, 14) = 90.0;   // lfemur rz
    const Eigen::MatrixXd features = extractor.extract_all(frames);
    REQUIRE(features.rows() == 3);
    REQUIRE(features.cols() == 8);
    Eigen::MatrixXd expected(3, 8);
    expected << 1, 0, 0, 0, 1, 0, 0, 0,                         //
        kHalfRoot2, kHalfRoot2, 0, 0, 1, 0, 0, 0,               //
        1, 0, 0, 0, kHalfRoot2, 0, 0, kHalfRoot2;
    CHECK((features - expected).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("extract_all rejects frames with too few values") {
    const auto extractor =
        mocapseg::FeatureExtractor::for_amc(hand_built_skeleton(), kAllBones, true, {"lowerback"});
    REQUIRE_THROWS_WITH(extractor.extract_all(Eigen::MatrixXd::Zero(2, 8)),
                        Catch::Contains("at least 9") && Catch::Contains("found 8"));
}

TEST_CASE("for_amc with radians") {
    const auto extractor =
        mocapseg::FeatureExtractor::for_amc(hand_built_skeleton(), kAllBones, false, {"rradius"});
    Eigen::MatrixXd frames = Eigen::MatrixXd::Zero(1, 17);
    frames(0, 9) = kPi / 2.0;
    const Eigen::MatrixXd features = extractor.extract_all(frames);
    require_quaternion(features.row(0).data(), kHalfRoot2, kHalfRoot2, 0, 0);
}

TEST_CASE("for_amc with the default joints gives 56 values") {
    using mocapseg::Dof;
    mocapseg::Skeleton skeleton;
    skeleton.bones.push_back(bone("root", {Dof::tx, Dof::ty, Dof::tz, Dof::rx, Dof::ry, Dof::rz}, -1));
    std::vector<int> present = {0};
    for (const std::string& name : mocapseg::default_joints()) {
        present.push_back(static_cast<int>(skeleton.bones.size()));
        skeleton.bones.push_back(bone(name, {Dof::rx, Dof::ry, Dof::rz}, 0));
    }
    const auto extractor = mocapseg::FeatureExtractor::for_amc(skeleton, present, true);
    REQUIRE(extractor.dimension() == 56);
    CHECK(extractor.joints()[13].name == "ltibia");
    CHECK(extractor.joints()[13].value_index == std::vector<int>{6 + 13 * 3, 7 + 13 * 3, 8 + 13 * 3});
}

TEST_CASE("for_amc rejects a joint that is not in the skeleton, naming it and the source") {
    REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor::for_amc(hand_built_skeleton(), kAllBones, true,
                                                            {"lowerback", "head"}, "walk.amc"),
                        Catch::StartsWith("walk.amc: ") && Catch::Contains("'head'"));
}

TEST_CASE("for_amc rejects a joint with rotational dofs but no values in the motion") {
    const std::vector<int> without_rradius = {0, 1, 2, 4, 5, 6};
    REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor::for_amc(hand_built_skeleton(), without_rradius, true,
                                                            {"rradius"}, "walk.amc"),
                        Catch::StartsWith("walk.amc: ") && Catch::Contains("'rradius'"));
}

TEST_CASE("for_amc rejects a joint without rotational dofs, as for_bvh rejects one without rotation channels") {
    // lhipjoint has no dofs: its features would be the identity in every frame.
    REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor::for_amc(hand_built_skeleton(), kAllBones, true,
                                                            {"lowerback", "lhipjoint"}, "walk.amc"),
                        Catch::StartsWith("walk.amc: ") && Catch::Contains("'lhipjoint'") &&
                            Catch::Contains("no rotational dofs"));
}

TEST_CASE("for_bvh applies the last-listed rotation channel first") {
    const mocapseg::BvhJointMap map = {{"root", "Hips"}, {"lowerback", "LowerBack"}, {"rradius", "RightForeArm"}};
    const auto extractor =
        mocapseg::FeatureExtractor::for_bvh(hand_built_hierarchy(), map, {"lowerback", "rradius", "root"});
    REQUIRE(extractor.dimension() == 12);
    const auto& joints = extractor.joints();
    CHECK(joints[0].value_index == std::vector<int>{8, 7, 6});   // Y, X, Z: listed Z X Y
    CHECK(joints[0].axes == std::vector<int>{1, 0, 2});
    CHECK(joints[1].value_index == std::vector<int>{9});
    CHECK(joints[1].axes == std::vector<int>{0});
    CHECK(joints[2].value_index == std::vector<int>{5, 4, 3});   // positions skipped
    CHECK(joints[2].axes == std::vector<int>{0, 1, 2});

    // LowerBack "Zrotation Xrotation Yrotation" = 90 90 0 is Rz(90) Rx(90): (1/2, 1/2, 1/2, 1/2).
    // Hips "Zrotation Yrotation Xrotation" = 30 -50 110 is Rz Ry Rx.
    const double frame[13] = {100, 200, 300, 30, -50, 110, 90, 90, 0, 90, 7, 8, 9};
    double out[12];
    extractor.extract(frame, out);
    require_quaternion(out, 0.5, 0.5, 0.5, 0.5);
    require_quaternion(out + 4, kHalfRoot2, kHalfRoot2, 0, 0);
    const Eigen::Quaterniond hips(out[8], out[9], out[10], out[11]);
    CHECK(hips.w() >= 0.0);
    CHECK((hips.toRotationMatrix() - expected_rotation({0, 1, 2}, {110, -50, 30})).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("for_bvh errors name the joint and the source") {
    const mocapseg::BvhHierarchy hierarchy = hand_built_hierarchy();
    SECTION("feature joint missing from the map") {
        const mocapseg::BvhJointMap map = {{"lowerback", "LowerBack"}};
        REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor::for_bvh(hierarchy, map, {"lowerback", "head"}, "take.bvh"),
                            Catch::StartsWith("take.bvh: ") && Catch::Contains("'head'"));
    }
    SECTION("mapped joint not in the hierarchy") {
        const mocapseg::BvhJointMap map = {{"head", "Head"}};
        REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor::for_bvh(hierarchy, map, {"head"}, "take.bvh"),
                            Catch::StartsWith("take.bvh: ") && Catch::Contains("'Head'") &&
                                Catch::Contains("'head'"));
    }
    SECTION("mapped joint without rotation channels") {
        const mocapseg::BvhJointMap map = {{"upperback", "Spine"}};
        REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor::for_bvh(hierarchy, map, {"upperback"}, "take.bvh"),
                            Catch::StartsWith("take.bvh: ") && Catch::Contains("'Spine'") &&
                                Catch::Contains("rotation channels"));
    }
}

TEST_CASE("the constructor rejects inconsistent joint channels") {
    REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor({{"knee", {1, 2}, {0}}}, true),
                        Catch::Contains("'knee'") && Catch::Contains("1 axes and 2 indices"));
    REQUIRE_THROWS_WITH(mocapseg::FeatureExtractor({{"knee", {1}, {5}}}, true),
                        Catch::Contains("'knee'") && Catch::Contains("found 5"));
}
