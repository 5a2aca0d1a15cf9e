// SPDX-License-Identifier: MIT
#include "mocapseg/stages/clips.hpp"
#include "mocapseg/error.hpp"

#include "test_support.hpp"

namespace {

void require_clip(const mocapseg::Clip& clip, Eigen::Index first, Eigen::Index size) {
    CHECK(clip.first == first);
    CHECK(clip.size == size);
}

}  // namespace

TEST_CASE("40 frames in clips of 15: two full clips and a shorter last one") {
    REQUIRE(mocapseg::clip_count(40, 15) == 3);
    const auto clips = mocapseg::clip_ranges(40, 15);
    REQUIRE(clips.size() == 3);
    require_clip(clips[0], 0, 15);
    require_clip(clips[1], 15, 15);
    require_clip(clips[2], 30, 10);
}

TEST_CASE("45 frames in clips of 15: exactly three clips, no empty one") {
    REQUIRE(mocapseg::clip_count(45, 15) == 3);
    const auto clips = mocapseg::clip_ranges(45, 15);
    REQUIRE(clips.size() == 3);
    require_clip(clips[0], 0, 15);
    require_clip(clips[1], 15, 15);
    require_clip(clips[2], 30, 15);
}

TEST_CASE("fewer frames than a clip: one short clip") {
    REQUIRE(mocapseg::clip_count(1, 15) == 1);
    const auto clips = mocapseg::clip_ranges(1, 15);
    REQUIRE(clips.size() == 1);
    require_clip(clips[0], 0, 1);
}

TEST_CASE("no frames: no clips") {
    REQUIRE(mocapseg::clip_count(0, 15) == 0);
    REQUIRE(mocapseg::clip_ranges(0, 15).empty());
}

TEST_CASE("clips of one frame") {
    REQUIRE(mocapseg::clip_count(4, 1) == 4);
    const auto clips = mocapseg::clip_ranges(4, 1);
    REQUIRE(clips.size() == 4);
    for (Eigen::Index i = 0; i < 4; ++i) require_clip(clips[static_cast<std::size_t>(i)], i, 1);
}

TEST_CASE("clips cover every frame once, in order") {
    for (Eigen::Index frames = 0; frames < 70; ++frames) {
        for (Eigen::Index k = 1; k < 20; ++k) {
            const auto clips = mocapseg::clip_ranges(frames, k);
            REQUIRE(static_cast<Eigen::Index>(clips.size()) == mocapseg::clip_count(frames, k));
            Eigen::Index next = 0;
            for (const auto& clip : clips) {
                REQUIRE(clip.first == next);
                REQUIRE(clip.size >= 1);
                REQUIRE(clip.size <= k);
                next += clip.size;
            }
            REQUIRE(next == frames);
        }
    }
}

TEST_CASE("a clip length below 1 or a negative frame count is an error") {
    REQUIRE_THROWS_WITH(mocapseg::clip_ranges(40, 0), Catch::Contains("clip length") && Catch::Contains("found 0"));
    REQUIRE_THROWS_WITH(mocapseg::clip_count(40, -3), Catch::Contains("clip length") && Catch::Contains("found -3"));
    REQUIRE_THROWS_WITH(mocapseg::clip_ranges(-1, 15), Catch::Contains("frame count") && Catch::Contains("found -1"));
    REQUIRE_THROWS_AS(mocapseg::clip_count(10, 0), mocapseg::Error);
}
