// SPDX-License-Identifier: MIT
// Tests of the derived validation sets (tests/derived_sets.hpp): hand-checkable properties of
// trimming, splicing, grafting and decimating the development recordings, and forward kinematics
// of a hand-written skeleton against positions computed by hand.
#include "derived_sets.hpp"
#include "test_support.hpp"

#include <mocapseg/eval/truth.hpp>
#include <mocapseg/features/motion_source.hpp>
#include <mocapseg/io/asf.hpp>
#include <mocapseg/base/atomic_file.hpp>

#include <cmath>
#include <filesystem>
#include <sstream>

namespace {

// Loaded once: every test below reads the same four recordings.
const std::vector<derived::Take>& development() {
    static const std::vector<derived::Take> takes =
        derived::load_development(test_support::cmu_data(""), test_support::exercise_data(""));
    return takes;
}

const derived::Take& recording(const std::string& name) {
    for (const derived::Take& t : development())
        if (t.name == name) return t;
    throw std::runtime_error("no recording " + name);
}

long segment_length(const mocapseg::TrialTruth& truth, std::size_t s) {
    return truth.segments.at(s).end_frame - truth.segments.at(s).start_frame + 1;
}

// An arm on a root: humerus 2 units along x, radius 1.5 units along x, both free to turn.
mocapseg::Skeleton arm_skeleton(const std::string& radius_axis) {
    std::istringstream in(":units\n  angle deg\n:root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n:bonedata\n"
                          "  begin\n    id 1\n    name humerus\n    direction 1 0 0\n    length 2\n    axis 0 0 0 XYZ\n"
                          "    dof rx ry rz\n  end\n"
                          "  begin\n    id 2\n    name radius\n    direction 1 0 0\n    length 1.5\n    axis " +
                          radius_axis + " XYZ\n    dof rx ry rz\n  end\n"
                          ":hierarchy\n  begin\n    root humerus\n    humerus radius\n  end\n");
    return mocapseg::parse_asf(in, "arm.asf");
}

Eigen::Vector3d hand_of(const mocapseg::Skeleton& skeleton, const std::vector<double>& values) {
    return derived::bone_ends(skeleton, values.data(), {0, 6, 9, 12}, true)[2];
}

}  // namespace

TEST_CASE("forward kinematics puts the hand where a 90 degree elbow puts it by hand") {
    const mocapseg::Skeleton straight = arm_skeleton("0 0 0");
    //                  root tx ty tz rx ry rz | humerus rx ry rz | radius rx ry rz
    CHECK((hand_of(straight, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}) - Eigen::Vector3d(3.5, 0, 0)).norm() < 1e-12);
    // Elbow bent 90 degrees about z: the forearm turns from +x to +y.
    CHECK((hand_of(straight, {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 90}) - Eigen::Vector3d(2, 1.5, 0)).norm() < 1e-12);
    // The root moved to (1, 2, 3) and turned 90 degrees about y: +x becomes -z.
    CHECK((hand_of(straight, {1, 2, 3, 0, 90, 0, 0, 0, 0, 0, 0, 90}) - Eigen::Vector3d(1, 3.5, 3 - 2)).norm() < 1e-12);
    // A bone axis of 90 degrees about z makes the bone's own x axis the global y: rx 90 then turns
    // the forearm about y, from +x to -z.
    const mocapseg::Skeleton tilted = arm_skeleton("0 0 90");
    CHECK((hand_of(tilted, {0, 0, 0, 0, 0, 0, 0, 0, 0, 90, 0, 0}) - Eigen::Vector3d(2, 0, -1.5)).norm() < 1e-12);
}

TEST_CASE("a trimmed take's truth is the recording's shifted by exactly the frames trimmed away") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& full = recording("86_01");   // cuts 550 ... 4065
    const derived::Take take = derived::trimmed(full, 1.5);
    const long first = 550 - 180;                        // 1.5 s at 120 fps before the first cut
    REQUIRE(take.truth.frames == 4065 + 180 - first);
    REQUIRE(take.truth.cuts.size() == full.truth.cuts.size());
    for (std::size_t c = 0; c < take.truth.cuts.size(); ++c) {
        CHECK(take.truth.cuts[c].earliest == full.truth.cuts[c].earliest - first);
        CHECK(take.truth.cuts[c].most_likely == full.truth.cuts[c].most_likely - first);
        CHECK(take.truth.cuts[c].latest == full.truth.cuts[c].latest - first);
    }
    CHECK(take.truth.cuts.front().most_likely == 180);
    CHECK(take.truth.frames - take.truth.cuts.back().most_likely == 180);
    CHECK(take.truth.segments.front().start_frame == 1);
    CHECK(take.truth.segments.back().end_frame == take.truth.frames);
    CHECK(take.motion.values.row(0) == full.motion.values.row(first));
    // 86_09's first cut may lie anywhere in 880..1045 (most likely 1020): kept 1 s before 1020, the
    // window starts before the take and is clipped to its first boundary.
    const derived::Take short_lead = derived::trimmed(recording("86_09"), 1.0);
    CHECK(short_lead.truth.cuts.front().earliest == 1);
    CHECK(short_lead.truth.cuts.front().most_likely == 120);
    CHECK(short_lead.truth.cuts.front().latest == 1045 - 900);
}

TEST_CASE("a shortened behaviour keeps its length within the allowed frames, the rest of the truth shifted") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& full = recording("86_01");   // segment 1: jump 551-1150
    for (const double remain : {1.5, 2.0, 3.0}) {
        const derived::Take take = derived::shortened(full, 1, remain);
        INFO(take.name);
        REQUIRE(take.splices.size() == 1);
        const long removed = take.splices.front().removed;
        CHECK(std::abs(segment_length(take.truth, 1) - std::lround(remain * 120)) <= 6);   // 0.05 s
        CHECK(segment_length(take.truth, 1) == segment_length(full.truth, 1) - removed);
        CHECK(take.truth.frames == full.truth.frames - removed);
        // The join keeps the first and last 0.25 s of the jump.
        CHECK(take.splices.front().boundary >= 550 + 30);
        CHECK(take.splices.front().boundary <= take.truth.segments[1].end_frame - 30);
        CHECK(take.truth.cuts[0].most_likely == 550);
        for (std::size_t c = 1; c < take.truth.cuts.size(); ++c) CHECK(take.truth.cuts[c].most_likely == full.truth.cuts[c].most_likely - removed);
    }
}

TEST_CASE("splicing a recording onto itself at the identical frame reproduces it exactly") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& full = recording("13_29");
    const derived::Take same = derived::spliced(full, {{1500, 1500, 0.0}}, "13_29 spliced at 1500");
    CHECK(same.motion.values == full.motion.values);
    CHECK(same.truth.cuts == full.truth.cuts);
    CHECK(same.truth.segments == full.truth.segments);
    CHECK(same.truth.frames == full.truth.frames);
    REQUIRE(same.splices.size() == 1);
    CHECK(same.splices.front().removed == 0);
}

TEST_CASE("across a splice the root continues on the floor, with steps no larger than the walk's own") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& full = recording("86_01");   // segment 2: walk 1151-1980, moving over the floor
    const derived::Take take = derived::shortened(full, 2, 2.0);
    const derived::Splice& s = take.splices.front();
    const long b = s.boundary, p = b, q = p + s.removed, half = 15;   // frame q takes frame p's place; blend 0.125 s a side
    const int x = take.motion.offsets[0] + 0, y = x + 1, z = x + 2;   // root order TX TY TZ
    const auto floor_step = [&](const derived::Take& t, long r) {
        return std::hypot(t.motion.values(r, x) - t.motion.values(r - 1, x), t.motion.values(r, z) - t.motion.values(r - 1, z));
    };
    double largest_walk_step = 0;
    for (long r = 1151; r < 1980; ++r) largest_walk_step = std::max(largest_walk_step, floor_step(full, r));
    for (long r = b - half - 1; r <= b + half + 1; ++r) CHECK(floor_step(take, r) <= largest_walk_step);
    // Before the blend the recording's own frames; after it the recording's from q on, moved on the
    // floor by root(p) - root(q) and otherwise the same.
    CHECK(take.motion.values.topRows(b - half) == full.motion.values.topRows(b - half));
    for (const long r : {b + half, b + half + 100}) {
        const long from = q + (r - b);
        CHECK(take.motion.values(r, x) - full.motion.values(from, x) == Approx(full.motion.values(p, x) - full.motion.values(q, x)).margin(1e-9));
        CHECK(take.motion.values(r, z) - full.motion.values(from, z) == Approx(full.motion.values(p, z) - full.motion.values(q, z)).margin(1e-9));
        CHECK(take.motion.values(r, y) == full.motion.values(from, y));   // height untouched
        CHECK(take.motion.values.row(r).tail(take.motion.values.cols() - 3) == full.motion.values.row(from).tail(take.motion.values.cols() - 3));
    }
}

TEST_CASE("a graft of arms changes the arm features only, and adds two cuts with the label split") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& walk = recording("86_01");   // walk 1151-1980, punch 1981-2500
    const long from = 1400, to = 1700;
    const derived::Take take = derived::grafted(walk, from, to, walk, 2100, "punch", "86_01 walk with punch arms");
    const Eigen::MatrixXd before = derived::features(walk), after = derived::features(take);
    // Feature joints: lowerback upperback thorax lowerneck upperneck head rhumerus rradius lhumerus
    // lradius rfemur rtibia lfemur ltibia, 4 values each.
    for (const int joint : {0, 1, 2, 3, 4, 5, 10, 11, 12, 13}) CHECK(after.middleCols(4 * joint, 4) == before.middleCols(4 * joint, 4));
    CHECK(after.topRows(from) == before.topRows(from));
    CHECK(after.bottomRows(after.rows() - to - 1) == before.bottomRows(before.rows() - to - 1));
    CHECK((after.row(1550).middleCols(24, 16) - before.row(1550).middleCols(24, 16)).norm() > 0.1);
    // In the middle the arms are the punch's own.
    const Eigen::MatrixXd source = derived::features(walk);
    CHECK((after.row(1550).middleCols(24, 16) - source.row(2100 + 150).middleCols(24, 16)).norm() < 1e-9);
    REQUIRE(take.truth.cuts.size() == walk.truth.cuts.size() + 2);
    CHECK(take.truth.cuts[2].most_likely == from + 15);
    CHECK(take.truth.cuts[3].most_likely == to + 1 - 15);
    CHECK(take.truth.cuts[2].latest - take.truth.cuts[2].earliest == 60);
    CHECK(take.truth.segments[3].label == "walk+punch");
    CHECK(take.truth.segments[3].start_frame == from + 16);
}

TEST_CASE("forward kinematics of a recorded walk keeps a foot on the floor and the head over the pelvis") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    // 86_09 walks, looks around and claps standing (no jumps): with the ASF's convention right, the
    // lower foot stays within a few centimetres of one height (1 unit = 5.6 cm) and the head high.
    const derived::Take& take = recording("86_09");
    const mocapseg::Skeleton& s = *take.skeleton;
    double lowest = 1e9, highest = -1e9, head = 1e9;
    for (long r = 0; r < take.motion.values.rows(); ++r) {
        const Eigen::VectorXd row = take.motion.values.row(r).transpose();
        const std::vector<Eigen::Vector3d> ends = derived::bone_ends(s, row.data(), take.motion.offsets, take.motion.degrees);
        const double foot = std::min(ends[static_cast<std::size_t>(s.find("ltoes"))].y(), ends[static_cast<std::size_t>(s.find("rtoes"))].y());
        lowest = std::min(lowest, foot), highest = std::max(highest, foot);
        head = std::min(head, ends[static_cast<std::size_t>(s.find("head"))].y() - ends[0].y());
    }
    INFO("lower toe between " << lowest << " and " << highest << ", head at least " << head << " above the root");
    CHECK(highest - lowest < 3.0);
    CHECK(head > 7.0);
}

TEST_CASE("the plausibility check passes recorded motion and counts an angle beyond the limits") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& walk = recording("86_01");
    const derived::Plausibility as_recorded = derived::check_plausibility(walk, 1200, 1300);
    CHECK(as_recorded.hand_to_torso >= derived::torso_radius(*walk.skeleton));
    CHECK(as_recorded.hand_to_legs >= derived::leg_radius(*walk.skeleton));
    derived::Take broken = walk;
    // The right elbow bent 160 degrees the wrong way (the radius allows 0..170 only).
    const int rradius = walk.skeleton->find("rradius");
    broken.motion.values(1250, walk.motion.offsets[static_cast<std::size_t>(rradius)]) = -160;
    const derived::Plausibility bent = derived::check_plausibility(broken, 1200, 1300);
    CHECK(bent.limit_violations == as_recorded.limit_violations + 1);
}

TEST_CASE("at 30 fps every 4th frame is kept and a truth frame b becomes ceil(b / 4)") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& full = recording("14_14");   // 4653 frames
    const derived::Take low = derived::decimated(full, 4);
    CHECK(low.fps == 30);
    REQUIRE(low.truth.frames == (4653 + 3) / 4);
    CHECK(low.motion.values.row(10) == full.motion.values.row(40));
    for (std::size_t c = 0; c < full.truth.cuts.size(); ++c) {
        CHECK(low.truth.cuts[c].most_likely == (full.truth.cuts[c].most_likely + 3) / 4);
        CHECK(low.truth.cuts[c].earliest == (full.truth.cuts[c].earliest + 3) / 4);
    }
    CHECK(low.truth.segments.back().end_frame == low.truth.frames);
}

TEST_CASE("a derived set written to disk reads back as the same motion and truth") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    derived::DerivedSet set{"trimmed", "test", {derived::trimmed(recording("86_09"), 2.0)}, true, {}};
    const mocapseg::TemporaryFolder temporary("derived-");
    const std::string folder = (temporary.path() / "trimmed").string();
    const std::vector<std::string> files = derived::write_set(set, folder);
    REQUIRE(files.size() == 4);   // the take, cuts.tsv, labels.tsv, 86.asf
    mocapseg::MotionSource source(files[0]);
    const Eigen::MatrixXd expected = derived::features(set.takes[0]);
    std::vector<double> row(static_cast<std::size_t>(source.dimension()));
    Eigen::Index f = 0;
    double largest = 0;
    for (; source.next(row.data()); ++f)
        largest = std::max(largest, (Eigen::Map<Eigen::RowVectorXd>(row.data(), source.dimension()) - expected.row(f)).cwiseAbs().maxCoeff());
    CHECK(f == expected.rows());
    CHECK(largest < 1e-7);
    const mocapseg::TruthSet truth = mocapseg::merge_truth(mocapseg::read_truth(folder + "/cuts.tsv"), mocapseg::read_truth(folder + "/labels.tsv"));
    const mocapseg::TrialTruth& back = truth.at(mocapseg::trial_name(files[0]));
    CHECK(back.cuts == set.takes[0].truth.cuts);
    CHECK(back.segments == set.takes[0].truth.segments);
    CHECK_THROWS_WITH(derived::write_set(set, folder), Catch::Contains("not empty"));   // never into a folder that holds files
}

TEST_CASE("a take at tempo 0.8 is the same frames and truth at 96 fps, every duration 1.25 times as long") {
    MOCAPSEG_REQUIRE_DEVELOPMENT_DATA();
    const derived::Take& full = recording("13_29");
    const derived::Take slow = derived::retimed(full, 0.8);
    CHECK(slow.fps == Approx(96));
    CHECK(slow.name == "13_29 at tempo 0.8");
    CHECK(slow.motion.values == full.motion.values);
    REQUIRE(slow.truth.cuts.size() == full.truth.cuts.size());
    for (std::size_t c = 0; c < full.truth.cuts.size(); ++c) CHECK(slow.truth.cuts[c] == full.truth.cuts[c]);
    // The knee raise starts at 22.5 s at 120 fps (2700 frames before it): 28.125 s at 96 fps.
    REQUIRE(full.truth.cuts[3].most_likely == 2701);
    CHECK((slow.truth.cuts[3].most_likely - 1) / slow.fps == Approx(28.125));
    CHECK_THROWS_AS(derived::retimed(full, 0), std::invalid_argument);
}
