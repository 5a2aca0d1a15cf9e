// SPDX-License-Identifier: MIT
// AMC -> BVH: the written BVH read back by the BVH reader gives the AMC's rotations.
#include "cli_run.hpp"
#include "test_support.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/features/convert.hpp"
#include "mocapseg/features/motion_source.hpp"
#include "mocapseg/io/amc.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/bvh_export.hpp"
#include "mocapseg/pipeline/segmenter.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;
using test_support::sample_data;

namespace {

Eigen::MatrixXd feature_rows(const std::string& path, const mocapseg::InputOptions& input = {}) {
    mocapseg::MotionSource source(path, input);
    std::vector<double> rows;
    Eigen::VectorXd row(source.dimension());
    long frames = 0;
    while (source.next(row.data())) {
        rows.insert(rows.end(), row.data(), row.data() + row.size());
        ++frames;
    }
    return Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>>(rows.data(), frames, source.dimension());
}

std::string converted(const std::string& amc, const std::string& name) {
    const fs::path path = cli_run::scratch("bvh-export-" + name) / (name + ".bvh");
    std::ofstream(path, std::ios::binary) << mocapseg::convert_to_bvh(amc);
    return path.string();
}

// The ASF `axis` frame C of a bone (angles applied in the order XYZ, x first), built from Eigen's
// angle-axis rotations rather than the converter's code.
Eigen::Quaterniond asf_axis(const mocapseg::Bone& bone) {
    REQUIRE(bone.axis_order == "XYZ");
    return Eigen::AngleAxisd(bone.axis.z() * M_PI / 180, Eigen::Vector3d::UnitZ()) *
           Eigen::AngleAxisd(bone.axis.y() * M_PI / 180, Eigen::Vector3d::UnitY()) *
           Eigen::AngleAxisd(bone.axis.x() * M_PI / 180, Eigen::Vector3d::UnitX());
}

// A skeleton whose bone axes are all turned, and two frames of motion for it: not the CMU data's
// axes, and a bone with two dofs.
const char* const turned_asf = R"(:version 1.10
:name turned
:units
  mass 1.0
  length 1.0
  angle deg
:documentation
  hand-made: every bone's axis turned
:root
  order TX TY TZ RX RY RZ
  axis XYZ
  position 0 0 0
  orientation 0 0 0
:bonedata
  begin
    id 1
    name lowerback
    direction 0 1 0
    length 2
    axis 30 -20 45 XYZ
    dof rx ry rz
  end
  begin
    id 2
    name upperback
    direction 0.6 0.8 0
    length 1
    axis 0 0 20 XYZ
    dof rx rz
  end
  begin
    id 3
    name lfemur
    direction 0 -1 0
    length 3
    axis -90 10 20 XYZ
    dof rx ry rz
  end
:hierarchy
  begin
    root lowerback lfemur
    lowerback upperback
  end
)";

const char* const turned_amc = R"(:FULLY-SPECIFIED
:DEGREES
1
root 0 0 0 10 20 30
lowerback 40 -25 60
upperback 35 -70
lfemur -50 30 80
2
root 1 0 0 -15 5 40
lowerback -20 45 10
upperback -60 25
lfemur 70 -40 -30
)";

// The turned skeleton and motion written to a scratch folder: the AMC's path.
std::string turned_take() {
    const fs::path dir = cli_run::scratch("bvh-export-turned");
    std::ofstream(dir / "turned.asf", std::ios::binary) << turned_asf;
    std::ofstream(dir / "turned.amc", std::ios::binary) << turned_amc;
    return (dir / "turned.amc").string();
}

const std::vector<std::string> turned_joints{"lowerback", "upperback", "lfemur"};

Eigen::Quaterniond about(int axis, double degrees) {
    return Eigen::Quaterniond(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::Unit(axis)));
}

// Each bone's world orientation in every frame, by the Acclaim rule W_bone = W_parent C M C^-1 (M its
// AMC rotation, x applied first, C its axis frame), from the AMC's numbers.
std::vector<std::vector<Eigen::Quaterniond>> asf_world(const mocapseg::Skeleton& skeleton, const mocapseg::AmcMotion& motion) {
    std::vector<std::vector<Eigen::Quaterniond>> world(static_cast<std::size_t>(motion.values.rows()));
    for (Eigen::Index f = 0; f < motion.values.rows(); ++f)
        for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
            const mocapseg::Bone& bone = skeleton.bones[b];
            Eigen::Quaterniond m = Eigen::Quaterniond::Identity();
            for (std::size_t d = 0; d < bone.dofs.size(); ++d) {
                const int axis = bone.dofs[d] == mocapseg::Dof::rx ? 0 : bone.dofs[d] == mocapseg::Dof::ry ? 1 : bone.dofs[d] == mocapseg::Dof::rz ? 2 : -1;
                if (axis >= 0) m = about(axis, motion.values(f, motion.offsets[b] + static_cast<Eigen::Index>(d))) * m;
            }
            const Eigen::Quaterniond c = bone.parent < 0 ? Eigen::Quaterniond::Identity() : asf_axis(bone);
            const Eigen::Quaterniond parent = bone.parent < 0 ? Eigen::Quaterniond::Identity() : world[static_cast<std::size_t>(f)][static_cast<std::size_t>(bone.parent)];
            world[static_cast<std::size_t>(f)].push_back(parent * c * m * c.conjugate());
        }
    return world;
}

// Each joint's world orientation in every frame of a BVH: its channels' rotations, the first listed
// outermost, after its parent's.
std::vector<std::vector<Eigen::Quaterniond>> bvh_world(const mocapseg::BvhMotion& motion) {
    using C = mocapseg::BvhChannel;
    std::vector<std::vector<Eigen::Quaterniond>> world(static_cast<std::size_t>(motion.values.rows()));
    for (Eigen::Index f = 0; f < motion.values.rows(); ++f)
        for (const mocapseg::BvhJoint& joint : motion.hierarchy.joints) {
            Eigen::Quaterniond r = joint.parent < 0 ? Eigen::Quaterniond::Identity() : world[static_cast<std::size_t>(f)][static_cast<std::size_t>(joint.parent)];
            for (std::size_t c = 0; c < joint.channels.size(); ++c) {
                const C channel = joint.channels[c];
                const int axis = channel == C::Xrotation ? 0 : channel == C::Yrotation ? 1 : channel == C::Zrotation ? 2 : -1;
                if (axis >= 0) r = r * about(axis, motion.values(f, joint.first_channel + static_cast<Eigen::Index>(c)));
            }
            world[static_cast<std::size_t>(f)].push_back(r);
        }
    return world;
}

// How the feature rows of an AMC and of its BVH compare, per joint block (w, x, y, z):
struct RowComparison {
    double w = 0;             // largest |w_bvh - w_amc|: the rotation angles
    double turned = 0;        // largest |v_bvh - C v_amc| over the vector parts
    double unturned = 0;      // largest |v_bvh - v_amc|: how far the rows are from the AMC's own
    double distances = 0;     // largest change of a distance between two frames' blocks
};

RowComparison compare_rows(const Eigen::MatrixXd& amc, const Eigen::MatrixXd& bvh, const mocapseg::Skeleton& skeleton,
                           const std::vector<std::string>& joints) {
    RowComparison result;
    REQUIRE(amc.rows() == bvh.rows());
    REQUIRE(amc.cols() == bvh.cols());
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Eigen::Matrix3d c = asf_axis(skeleton.bones[static_cast<std::size_t>(skeleton.find(joints[j]))]).toRotationMatrix();
        const auto col = static_cast<Eigen::Index>(4 * j);
        for (Eigen::Index f = 0; f < amc.rows(); ++f) {
            const Eigen::Vector3d v_amc = amc.block<1, 3>(f, col + 1).transpose(), v_bvh = bvh.block<1, 3>(f, col + 1).transpose();
            result.w = std::max(result.w, std::abs(amc(f, col) - bvh(f, col)));
            result.turned = std::max(result.turned, (v_bvh - c * v_amc).cwiseAbs().maxCoeff());
            result.unturned = std::max(result.unturned, (v_bvh - v_amc).cwiseAbs().maxCoeff());
            // Distances from this frame to a spread of others (all pairs would be 4579^2).
            for (Eigen::Index g = 0; g < amc.rows(); g += 1 + amc.rows() / 50)
                result.distances = std::max(result.distances, std::abs((amc.block<1, 4>(f, col) - amc.block<1, 4>(g, col)).norm() -
                                                                       (bvh.block<1, 4>(f, col) - bvh.block<1, 4>(g, col)).norm()));
        }
    }
    return result;
}

}  // namespace

TEST_CASE("an AMC converted to BVH keeps each bone's channel order, the root's translation first") {
    const std::string bvh = converted(sample_data("sample.amc"), "order");
    const mocapseg::BvhMotion motion = mocapseg::read_bvh(bvh);
    using C = mocapseg::BvhChannel;
    const mocapseg::BvhHierarchy& h = motion.hierarchy;
    CHECK(h.joints[0].name == "root");
    CHECK(h.joints[0].channels == std::vector<C>{C::Xposition, C::Yposition, C::Zposition, C::Zrotation, C::Yrotation, C::Xrotation});
    // dof rx ry rz (x first): BVH applies the last listed first, so Z Y X
    CHECK(h.joints[static_cast<std::size_t>(h.find("lfemur"))].channels == std::vector<C>{C::Zrotation, C::Yrotation, C::Xrotation});
    CHECK(mocapseg::bvh_frame_rate(motion.frame_time) == 120.0);
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(sample_data("sample.asf"));
    CHECK(h.joints.size() == skeleton.bones.size());
    // A joint starts where its parent bone ends.
    const mocapseg::Bone& femur = skeleton.bones[static_cast<std::size_t>(skeleton.find("lfemur"))];
    CHECK(h.joints[static_cast<std::size_t>(h.find("ltibia"))].offset.isApprox(femur.direction * femur.length, 1e-12));
}

TEST_CASE("an AMC converted to BVH reads back as the AMC's feature rows") {
    // The sample skeleton's axes are all 0, so BVH and ASF rotations are the same rotations.
    const Eigen::MatrixXd amc = feature_rows(sample_data("sample.amc"));
    const Eigen::MatrixXd bvh = feature_rows(converted(sample_data("sample.amc"), "rows"));
    REQUIRE(bvh.rows() == amc.rows());
    REQUIRE(bvh.cols() == amc.cols());
    CHECK((bvh - amc).cwiseAbs().maxCoeff() < 1e-6);
}

// Why the rows cannot be the AMC's. A BVH joint has no rest orientation of its own: its channels
// rotate it relative to axes aligned with its parent's, and its rest pose (all channels 0) is the
// ASF's. If every frame's world pose is the AMC's (checked here against the Acclaim rule), a joint's
// rotation is forced: R = W_parent^-1 W_bone = C M C^-1. Its feature block is then (w, C v) for the
// AMC's (w, v): the same angle, the vector part turned by the bone's axis frame C, which equals v
// only where v lies along C's own axis. No faithful BVH of the skeleton reads as the AMC's rows, so
// what is kept is what the cuts depend on: w exactly, and every distance between two frames' rows
// (turning by C is an isometry), as the following tests check.
TEST_CASE("an AMC with turned bone axes converts to the BVH whose every frame's world pose is the AMC's") {
    const std::string amc = turned_take();
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(fs::path(amc).replace_extension(".asf").string());
    const std::vector<std::vector<Eigen::Quaterniond>> expected = asf_world(skeleton, mocapseg::read_amc(amc, skeleton));
    const std::vector<std::vector<Eigen::Quaterniond>> got = bvh_world(mocapseg::read_bvh(converted(amc, "turned-world")));
    REQUIRE(got.size() == 2);
    for (std::size_t f = 0; f < got.size(); ++f)
        for (std::size_t b = 0; b < skeleton.bones.size(); ++b) {
            INFO("frame " << f + 1 << " bone " << skeleton.bones[b].name);
            CHECK(std::abs(std::abs(expected[f][b].dot(got[f][b])) - 1.0) < 1e-12);
        }
}

TEST_CASE("an AMC with turned bone axes reads back from BVH with the AMC's angles and the AMC's distances between frames") {
    const std::string amc = turned_take();
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(fs::path(amc).replace_extension(".asf").string());
    mocapseg::InputOptions input;
    input.joints = turned_joints;
    const Eigen::MatrixXd amc_rows = feature_rows(amc, input);
    // Three of the CMU names are no built-in rig: the BVH's joints named as they are.
    input.joint_map = (fs::path(amc).parent_path() / "turned.map").string();
    std::ofstream(input.joint_map) << "lowerback lowerback\nupperback upperback\nlfemur lfemur\n";
    const RowComparison rows = compare_rows(amc_rows, feature_rows(converted(amc, "turned-rows"), input), skeleton, turned_joints);
    CHECK(rows.w < 1e-12);
    CHECK(rows.turned < 1e-12);
    CHECK(rows.distances < 1e-12);
    // ... and not the AMC's rows: the vector parts are turned, by as much as the axes make them.
    CHECK(rows.unturned > 0.3);
}

TEST_CASE("CMU takes convert to BVH with the AMC's angles and distances between frames") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    for (const std::string& amc : {test_support::cmu_data("86_01.amc"), test_support::exercise_data("13_29.amc")}) {
        INFO(amc);
        const mocapseg::Skeleton skeleton = mocapseg::read_asf(mocapseg::find_skeleton(amc));
        const RowComparison rows = compare_rows(feature_rows(amc), feature_rows(converted(amc, fs::path(amc).stem().string())), skeleton,
                                                mocapseg::default_joints());
        CHECK(rows.w < 1e-12);
        CHECK(rows.turned < 1e-12);
        CHECK(rows.distances < 1e-12);
        CHECK(rows.unturned > 1.0);   // the femurs' and humeri's axes are turned (by 20 degrees and more)
    }
}

TEST_CASE("a CMU take converted to BVH is cut where the AMC is, on all four development recordings") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    for (const std::string& amc : {test_support::cmu_data("86_01.amc"), test_support::cmu_data("86_09.amc"),
                                   test_support::exercise_data("13_29.amc"), test_support::exercise_data("14_14.amc")}) {
        INFO(amc);
        const mocapseg::Segmentation a = mocapseg::fit_file(amc, {}).segment();
        const mocapseg::Segmentation b = mocapseg::fit_file(converted(amc, fs::path(amc).stem().string() + "-cuts"), {}).segment();
        std::vector<long> cuts_a, cuts_b;
        for (const mocapseg::Cut& cut : a.cuts) cuts_a.push_back(cut.frame);
        for (const mocapseg::Cut& cut : b.cuts) cuts_b.push_back(cut.frame);
        CHECK(cuts_a == cuts_b);
    }
}

TEST_CASE("mocapseg-cli convert writes the BVH, and refuses to overwrite its input") {
    const fs::path dir = cli_run::scratch("convert-cli");
    const std::string out = (dir / "sample.bvh").string();
    const cli_run::Run run = cli_run::cli("convert --to bvh " + cli_run::quoted(sample_data("sample.amc")) + " -o " + cli_run::quoted(out));
    CHECK(run.status == 0);
    CHECK(run.err.empty());
    CHECK(mocapseg::read_bvh(out).values.rows() == feature_rows(sample_data("sample.amc")).rows());

    const cli_run::Run onto_input = cli_run::cli("convert --to bvh " + cli_run::quoted(sample_data("sample.amc")) + " -o " +
                                                 cli_run::quoted(sample_data("sample.amc")));
    CHECK(onto_input.status == 2);
    CHECK_THAT(onto_input.err, Catch::Contains("is the input"));

    const cli_run::Run bvh_again = cli_run::cli("convert --to bvh " + cli_run::quoted(out) + " -o " + cli_run::quoted((dir / "again.bvh").string()));
    CHECK(bvh_again.status == 1);
    CHECK_THAT(bvh_again.err, Catch::Contains("nothing to convert"));
    CHECK_FALSE(fs::exists(dir / "again.bvh"));

    const cli_run::Run other_format = cli_run::cli("convert --to fbx " + cli_run::quoted(sample_data("sample.amc")) + " -o x.fbx");
    CHECK(other_format.status == 2);
}
