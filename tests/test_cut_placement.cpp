// SPDX-License-Identifier: MIT
// Fine placement of cuts by the poses on either side.
#include "test_support.hpp"

#include <mocapseg/stages/cut_placement.hpp>

namespace {

// Clips of 15 frames whose mean poses are rows of `poses` (dimension = columns).
mocapseg::ClipMeans clips_of(const Eigen::MatrixXd& poses) {
    mocapseg::ClipMeans means(static_cast<int>(poses.cols()));
    for (Eigen::Index i = 0; i < poses.rows(); ++i) means.push(poses.row(i).replicate(15, 1));
    return means;
}

}  // namespace

TEST_CASE("a cut moves to where the pose changes, within its window") {
    Eigen::MatrixXd poses = Eigen::MatrixXd::Zero(40, 1);
    poses.bottomRows(27).setOnes();   // the pose changes at clip 13
    const mocapseg::ClipMeans means = clips_of(poses);
    CHECK(mocapseg::place_cuts(means, {10}, {8, 2}) == std::vector<Eigen::Index>{13});
    CHECK(mocapseg::place_cuts(means, {16}, {8, 2}) == std::vector<Eigen::Index>{13});
    // Out of reach: the cut moves as far as its window lets it, toward the change (separation 0: the
    // side after it holds both poses, so the change is only 7.7 times their variance, below the default 9).
    CHECK(mocapseg::place_cuts(means, {5}, {3, 1, 0.0}) == std::vector<Eigen::Index>{8});
    CHECK(mocapseg::place_cuts(means, {5}, {3, 1}) == std::vector<Eigen::Index>{5});
    // Window 0 leaves cuts alone.
    CHECK(mocapseg::place_cuts(means, {10}, {0, 2}) == std::vector<Eigen::Index>{10});
}

TEST_CASE("every feature counts by its own spread: a small change outweighs a large steady swing") {
    // Feature 0 swings by 10 every clip and does not change; feature 1 steps by 0.1 at clip 20.
    Eigen::MatrixXd poses(40, 2);
    for (Eigen::Index i = 0; i < 40; ++i) poses.row(i) << (i % 2 ? 10.0 : -10.0), (i < 20 ? 0.0 : 0.1);
    CHECK(mocapseg::place_cuts(clips_of(poses), {17}, {6, 2, 0.0}) == std::vector<Eigen::Index>{20});
}

TEST_CASE("only a clear change of posture moves a cut: the pose change against the sides' spread") {
    // The same recording. Worked out by hand for the cut at 17, guard 2 (references: clips 0-14 and
    // 19-39, standardised): squared change of the mean poses 3.50, spreads 0.995 and 1.172, so the
    // change is 3.2 times the mean spread.
    Eigen::MatrixXd poses(40, 2);
    for (Eigen::Index i = 0; i < 40; ++i) poses.row(i) << (i % 2 ? 10.0 : -10.0), (i < 20 ? 0.0 : 0.1);
    CHECK(mocapseg::place_cuts(clips_of(poses), {17}, {6, 2, 2.5}) == std::vector<Eigen::Index>{20});
    CHECK(mocapseg::place_cuts(clips_of(poses), {17}, {6, 2, 4.5}) == std::vector<Eigen::Index>{17});
    // A side of one clip (here the guard leaves clip 0 alone before the cut at 3) has no spread to
    // weigh the change against: the cut stays, unless separation 0 asks every cut to move.
    Eigen::MatrixXd step = Eigen::MatrixXd::Zero(40, 1);
    step.bottomRows(35).setOnes();   // the pose changes at clip 5
    CHECK(mocapseg::place_cuts(clips_of(step), {3}, {4, 2, 1.0}) == std::vector<Eigen::Index>{3});
    CHECK(mocapseg::place_cuts(clips_of(step), {3}, {4, 2, 0.0}) == std::vector<Eigen::Index>{5});
    // Sides that do not differ at all never move a cut, whatever the separation asked for.
    const Eigen::MatrixXd still = Eigen::MatrixXd::Ones(40, 2);
    CHECK(mocapseg::place_cuts(clips_of(still), {17}, {6, 2, 0.0}) == std::vector<Eigen::Index>{17});
}

TEST_CASE("two cuts that find the same change become one, the result is sorted") {
    // Poses 0, 1, 2 on clips 0-9, 10-19, 20-29. Cuts 8 and 12 both move to the change at 10 (worked
    // out by hand: each clip goes to the side whose reference pose is nearer), 22 moves to 20.
    Eigen::MatrixXd poses = Eigen::MatrixXd::Zero(30, 1);
    poses.middleRows(10, 10).setConstant(1.0);
    poses.bottomRows(10).setConstant(2.0);
    // Separation 0: the references reach across the neighbouring change, so the gate is set aside here.
    CHECK(mocapseg::place_cuts(clips_of(poses), {8, 12, 22}, {5, 1, 0.0}) == std::vector<Eigen::Index>{10, 20});
}
