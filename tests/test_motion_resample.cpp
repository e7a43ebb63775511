#include <catch2/catch.hpp>
#include <cmath>

#include "host/motion/rotation.h"
#include "host/motion/smplx_pose.h"

using namespace sigcl::motion;

namespace {

// Joint j turns about its own fixed axis at a constant rate: angle(t) = w_j · t seconds.
PoseTrack spinning(int n_frames, double fps) {
  PoseTrack p;
  p.n_frames = n_frames;
  p.poses.resize(static_cast<std::size_t>(n_frames) * kPoseWidth);
  p.trans.resize(static_cast<std::size_t>(n_frames) * 3);
  for (int f = 0; f < n_frames; ++f) {
    const double t = f / fps;
    for (int j = 0; j < kJoints; ++j) {
      const double angle = 0.02 * (j + 1) * t;  // stays below π over the clip
      const int axis = j % 3;
      p.poses[static_cast<std::size_t>(f) * kPoseWidth + 3 * j + axis] = angle;
    }
    p.trans[3 * static_cast<std::size_t>(f)] = 0.5 * t;  // 0.5 m/s along X
    p.trans[3 * static_cast<std::size_t>(f) + 1] = 1.0;
  }
  return p;
}

}  // namespace

TEST_CASE("resample: frame count spans the source's duration", "[motion][resample]") {
  CHECK(resample_clip(spinning(90, 60), 60).n_frames == 45);  // 89/60 s -> frames 0..44
  CHECK(resample_clip(spinning(121, 120), 120).n_frames == 31);
  CHECK(resample_clip(spinning(25, 24), 24).n_frames == 31);  // 1 s at 24 -> 30 FPS: 0..30
  CHECK(resample_clip(spinning(1, 50), 50).n_frames == 1);
  const PoseTrack same = spinning(10, 30);
  CHECK(resample_clip(same, 30).poses == same.poses);
}

TEST_CASE("resample: constant-rate rotations and translations land where the time says",
          "[motion][resample]") {
  for (double src : {24.0, 25.0, 60.0, 100.0, 120.0}) {
    const int n = static_cast<int>(2 * src) + 1;  // 2 s
    const PoseTrack out = resample_clip(spinning(n, src), src);
    REQUIRE(out.n_frames == 61);
    for (int i = 0; i < out.n_frames; ++i) {
      const double t = i / 30.0;
      for (int j = 0; j < kJoints; ++j) {
        const double* aa = &out.poses[static_cast<std::size_t>(i) * kPoseWidth + 3 * j];
        // Slerp between two frames of a constant-rate turn about one axis is exact.
        CHECK(aa[j % 3] == Approx(0.02 * (j + 1) * t).margin(1e-9));
        CHECK(std::fabs(aa[(j + 1) % 3]) < 1e-12);
      }
      CHECK(out.trans[3 * static_cast<std::size_t>(i)] == Approx(0.5 * t).margin(1e-12));
      CHECK(out.trans[3 * static_cast<std::size_t>(i) + 1] == Approx(1.0));
    }
  }
}

TEST_CASE("resample: slerp between distant keys stays on the rotation path", "[motion][resample]") {
  // Two frames at 2 FPS, 0 and 120° about Y: the 30 FPS frames in between turn evenly.
  PoseTrack p;
  p.n_frames = 2;
  p.poses.assign(2 * kPoseWidth, 0.0);
  p.trans.assign(6, 0.0);
  p.poses[kPoseWidth + 1] = 2 * M_PI / 3;
  const PoseTrack out = resample_clip(p, 2);
  REQUIRE(out.n_frames == 16);
  for (int i = 0; i < 16; ++i) {
    CHECK(out.poses[static_cast<std::size_t>(i) * kPoseWidth + 1] ==
          Approx(2 * M_PI / 3 * i / 15.0).margin(1e-9));
    CHECK(out.poses[static_cast<std::size_t>(i) * kPoseWidth] == Approx(0).margin(1e-12));
  }
}
