// SPDX-License-Identifier: MIT
// AMC -> BVH: the written BVH read back by the BVH reader gives the AMC's rotations.
#include "cli_run.hpp"
#include "test_support.hpp"

#include "mocapseg/error.hpp"
#include "mocapseg/features/convert.hpp"
#include "mocapseg/features/motion_source.hpp"
#include "mocapseg/io/asf.hpp"
#include "mocapseg/io/bvh.hpp"
#include "mocapseg/io/bvh_export.hpp"
#include "mocapseg/pipeline/segmenter.hpp"

#include <Eigen/Geometry>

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

TEST_CASE("an AMC with turned bone axes converts to the BVH rotations C M C^-1, the same angles") {
    MOCAPSEG_REQUIRE_CMU_DATA();
    const std::string amc = test_support::cmu_data("86_01.amc");
    const mocapseg::Skeleton skeleton = mocapseg::read_asf(test_support::cmu_data("86.asf"));
    const Eigen::MatrixXd amc_rows = feature_rows(amc);
    const Eigen::MatrixXd bvh_rows = feature_rows(converted(amc, "86_01"));
    REQUIRE(bvh_rows.rows() == amc_rows.rows());
    const std::vector<std::string>& joints = mocapseg::default_joints();
    double largest = 0.0;
    for (std::size_t j = 0; j < joints.size(); ++j) {
        const Eigen::Quaterniond c = asf_axis(skeleton.bones[static_cast<std::size_t>(skeleton.find(joints[j]))]);
        const auto col = static_cast<Eigen::Index>(4 * j);
        for (Eigen::Index f = 0; f < amc_rows.rows(); ++f) {
            const Eigen::Quaterniond m(amc_rows(f, col), amc_rows(f, col + 1), amc_rows(f, col + 2), amc_rows(f, col + 3));
            const Eigen::Quaterniond expected = c * m * c.conjugate();
            const Eigen::Quaterniond got(bvh_rows(f, col), bvh_rows(f, col + 1), bvh_rows(f, col + 2), bvh_rows(f, col + 3));
            largest = std::max(largest, 1.0 - std::abs(expected.dot(got)));
            largest = std::max(largest, std::abs(amc_rows(f, col) - bvh_rows(f, col)));   // w: the angle itself
        }
    }
    CHECK(largest < 1e-9);
    // And the cuts, from those rows, are the AMC's.
    const mocapseg::Segmentation a = mocapseg::fit_file(amc, {}).segment();
    const mocapseg::Segmentation b = mocapseg::fit_file(converted(amc, "86_01-cuts"), {}).segment();
    REQUIRE(a.cuts.size() == b.cuts.size());
    for (std::size_t i = 0; i < a.cuts.size(); ++i) CHECK(std::abs(a.cuts[i].frame - b.cuts[i].frame) <= 1);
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
