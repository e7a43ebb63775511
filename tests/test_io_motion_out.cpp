#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "host/io/bvh.h"
#include "host/io/motion_out.h"
#include "host/io/npz.h"
#include "host/io/smplx_clip.h"
#include "host/io/smplx_model.h"
#include "host/motion/rest_skeleton.h"
#include "host/motion/rotation.h"
#include "tests/support.h"
#include "tests/test_io_support.h"

using namespace sigcl;
using namespace sigcl::io;
using namespace sigcl::motion;
using sigcl::test::check_input_error;

namespace {

// A denormalised motion [L, 337]: random joint rotations in rot6d, a walking root, contacts.
struct Motion {
  int n;
  std::vector<double> poses;  // the axis-angle the features were made from
  std::vector<float> features;
};

Motion random_motion(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0, 0.6);
  Motion m{n, {}, std::vector<float>(static_cast<std::size_t>(n) * kFeatures)};
  for (int t = 0; t < n; ++t) {
    for (int j = 0; j < kJoints; ++j) {
      const Vec3 aa{g(rng), g(rng), g(rng)};
      m.poses.insert(m.poses.end(), aa.begin(), aa.end());
      const Rot6d r = matrix_to_rot6d(axis_angle_to_matrix(aa));
      for (int c = 0; c < 6; ++c)
        m.features[static_cast<std::size_t>(t) * kFeatures + 6 * j + c] = static_cast<float>(r[c]);
    }
    m.features[static_cast<std::size_t>(t) * kFeatures + kTransOffset] = 0.01f * t;
    m.features[static_cast<std::size_t>(t) * kFeatures + kTransOffset + 1] = 0.9f;
    m.features[static_cast<std::size_t>(t) * kFeatures + kContactOffset] = 1.0f;
  }
  return m;
}

}  // namespace

TEST_CASE("motion out: features become BEAT2 npz members with the contract's keys",
          "[io][motion_out]") {
  const Motion m = random_motion(12, 1);
  const PoseTrack track = features_to_pose_track(m.features, m.n);
  for (std::size_t i = 0; i < m.poses.size(); ++i)
    CHECK(track.poses[i] == Approx(m.poses[i]).margin(1e-5));
  const std::string path = test::temp_dir() + "/out.npz";
  write_beat2_npz(path, track);
  const NpzReader r = NpzReader::open(path);
  CHECK(r.get("poses").shape == std::vector<std::size_t>{12, 165});
  CHECK(r.get("trans").shape == std::vector<std::size_t>{12, 3});
  CHECK(r.get("betas").shape == std::vector<std::size_t>{300});
  CHECK(r.get("expressions").shape == std::vector<std::size_t>{12, 100});
  CHECK(r.get("model").as_string() == "smplx2020");
  CHECK(r.get("gender").as_string() == "neutral");
  CHECK(r.get("mocap_frame_rate").as_scalar() == 30);
  const auto trans = r.get("trans").as_float32();
  CHECK(trans[3 * 5] == Approx(0.05f));
  CHECK(trans[3 * 5 + 1] == Approx(0.9f));
  for (float b : r.get("betas").as_float32()) CHECK(b == 0);
  // Read back as a gesture clip, the written file is the same motion (30 FPS, no resampling).
  const MotionClip again = load_smplx_clip(path);
  CHECK(again.n_frames == 12);
  for (std::size_t t = 0; t < 12; ++t)
    for (int c = 0; c < kRotChannels; ++c)
      CHECK(again.rot6d[t * kRotChannels + c] ==
            Approx(m.features[t * kFeatures + c]).margin(1e-5));
}

TEST_CASE("motion out: numpy loads the BEAT2 npz with the expected dtypes", "[io][motion_out]") {
  const std::string path = test::temp_dir() + "/beat2.npz";
  write_beat2_npz(path, features_to_pose_track(random_motion(5, 2).features, 5));
  const auto r = test::run_numpy(
      "d = np.load('" + path +
      "'); print(sorted(d.files), d['poses'].dtype, d['poses'].shape, d['expressions'].shape, "
      "str(d['model']), str(d['gender']), int(d['mocap_frame_rate']))");
  CHECK(r.exit_code == 0);
  CHECK(r.output ==
        "['betas', 'expressions', 'gender', 'mocap_frame_rate', 'model', 'poses', 'trans'] float32 "
        "(5, 165) (5, 100) "
        "smplx2020 neutral 30\n");
}

TEST_CASE("BVH: written and re-parsed with 55 joints, 168 channels and every frame", "[io][bvh]") {
  const Motion m = random_motion(7, 3);
  const PoseTrack track = features_to_pose_track(m.features, m.n);
  const std::string path = test::temp_dir() + "/out.bvh";
  write_bvh(path, neutral_rest_skeleton(), track, 30);
  const BvhFile f = parse_bvh(test::read_bytes(path), path);
  CHECK(f.joints.size() == 55);
  CHECK(f.channel_count == 6 + 54 * 3);
  CHECK(f.frames == 7);
  CHECK(f.frame_time == Approx(1.0 / 30));
  REQUIRE(f.values.size() == 7u * 168);
  // Joint names and parents are the rig's; offsets are rest bone vectors.
  std::vector<int> order;  // file position -> SMPL-X index
  for (const auto& j : f.joints) order.push_back(joint_index(j.name));
  for (std::size_t k = 0; k < f.joints.size(); ++k) {
    REQUIRE(order[k] >= 0);
    const int p = f.joints[k].parent < 0 ? -1 : order[static_cast<std::size_t>(f.joints[k].parent)];
    CHECK(p == joint_parents()[order[k]]);
    if (p >= 0)
      for (int c = 0; c < 3; ++c)
        CHECK(f.joints[k].offset[c] == Approx(neutral_rest_skeleton().joints[order[k]][c] -
                                              neutral_rest_skeleton().joints[p][c])
                                           .margin(1e-6));
  }
  CHECK(f.joints[0].channels == std::vector<std::string>{"Xposition", "Yposition", "Zposition",
                                                         "Zrotation", "Yrotation", "Xrotation"});
  // The channels rebuild each joint's rotation (Rz·Ry·Rx) and the root's world position.
  for (int t = 0; t < f.frames; ++t) {
    const double* v = &f.values[static_cast<std::size_t>(t) * 168];
    CHECK(v[0] == Approx(neutral_rest_skeleton().joints[0][0] + 0.01 * t).margin(1e-5));
    CHECK(v[1] == Approx(neutral_rest_skeleton().joints[0][1] + 0.9).margin(1e-5));
    for (std::size_t k = 0; k < f.joints.size(); ++k) {
      const double* e = v + 3 + 3 * k;
      const double* aa = &m.poses[static_cast<std::size_t>(t) * kPoseWidth + 3 * order[k]];
      CHECK(angle_between(bvh_zyx_to_matrix(e[0], e[1], e[2]),
                          axis_angle_to_matrix({aa[0], aa[1], aa[2]})) < 1e-4);
    }
  }
}

TEST_CASE("BVH: Euler decomposition round-trips, gimbal lock included", "[io][bvh]") {
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-179, 179), uy(-89, 89);
  for (int k = 0; k < 300; ++k) {
    const Mat3 r = bvh_zyx_to_matrix(u(rng), uy(rng), u(rng));
    const Vec3 e = matrix_to_bvh_zyx(r);
    CHECK(angle_between(r, bvh_zyx_to_matrix(e[0], e[1], e[2])) < 1e-9);
  }
  const Mat3 lock = bvh_zyx_to_matrix(30, 90, 10);
  const Vec3 e = matrix_to_bvh_zyx(lock);
  CHECK(angle_between(lock, bvh_zyx_to_matrix(e[0], e[1], e[2])) < 1e-6);
}

TEST_CASE("BVH: malformed files are refused with the line", "[io][bvh]") {
  const PoseTrack track = features_to_pose_track(random_motion(3, 4).features, 3);
  const std::string text = format_bvh(neutral_rest_skeleton(), track, 30);
  check_input_error([&] { parse_bvh(text.substr(0, text.size() - 20), "cut.bvh"); },
                    {"cut.bvh", "unexpected end of file"});
  check_input_error([&] { parse_bvh(text + " 1.0", "extra.bvh"); }, {"extra.bvh", "extra values"});
  check_input_error([] { parse_bvh("", "e.bvh"); }, {"e.bvh", "empty"});
  check_input_error([] { parse_bvh("HIERARCHY\nROOT a\n{\nOFFSET 0 0 x\n", "o.bvh"); },
                    {"o.bvh", "line 4", "OFFSET"});
  check_input_error(
      [] { parse_bvh("HIERARCHY\nROOT a\n{\nOFFSET 0 0 0\nCHANNELS 1 Wrotation\n}", "c.bvh"); },
      {"c.bvh", "line 5", "unknown channel"});
}

TEST_CASE("BVH: a failed write leaves no file behind", "[io][bvh]") {
  const std::string dir = test::temp_dir();
  const PoseTrack track = features_to_pose_track(random_motion(2, 5).features, 2);
  check_input_error(
      [&] { write_bvh(dir + "/missing/out.bvh", neutral_rest_skeleton(), track, 30); },
      {"out.bvh", "cannot write"});
  check_input_error([&] { write_beat2_npz(dir + "/missing/out.npz", track); },
                    {"out.npz", "cannot write"});
  CHECK(test::list_dir(dir).empty());
}

TEST_CASE("rest skeleton: the neutral table is the rig, standing upright and symmetric",
          "[io][bvh]") {
  const RestSkeleton& sk = neutral_rest_skeleton();
  CHECK(sk.source.find("smplx_neutral_joints.csv") != std::string::npos);
  const auto y = [&](const char* n) { return sk.joints[joint_index(n)][1]; };
  CHECK(y("head") > y("neck"));
  CHECK(y("neck") > y("pelvis"));
  CHECK(y("pelvis") > y("left_knee"));
  CHECK(y("left_knee") > y("left_ankle"));
  CHECK(y("head") - y("left_foot") ==
        Approx(1.55).margin(0.1));  // a person's height, minus the skull top
  for (int j = 0; j < kJoints; ++j) {
    std::string name = joint_names()[j];
    if (name.rfind("left_", 0) != 0) continue;
    const int r = joint_index("right_" + name.substr(5));
    REQUIRE(r >= 0);
    CHECK(sk.joints[j][0] > 0);  // +X is the body's left
    CHECK(sk.joints[j][0] == Approx(-sk.joints[r][0]));
    CHECK(sk.joints[j][1] == Approx(sk.joints[r][1]));
    CHECK(sk.joints[j][2] == Approx(sk.joints[r][2]));
  }
  // The committed file is what is compiled in.
  const RestSkeleton file = parse_rest_skeleton_csv(
      test::read_bytes(test::source_path("data/smplx_neutral_joints.csv")), "f");
  for (int j = 0; j < kJoints; ++j) CHECK(file.joints[j] == sk.joints[j]);
}

TEST_CASE("rest skeleton: from an SMPL-X model file, joints = J_regressor . v_template",
          "[io][bvh]") {
  // A tiny stand-in model: 4 vertices, each joint the mean of two of them.
  const std::vector<double> v = {0, 0, 0, 1, 0, 0, 0, 2, 0, 0, 0, 3};
  std::vector<double> jr(55 * 4, 0.0);
  for (int j = 0; j < 55; ++j) {
    jr[j * 4 + j % 4] = 0.5;
    jr[j * 4 + (j + 1) % 4] = 0.5;
  }
  NpzWriter w;
  w.add("v_template", NpyArray::from_float64({4, 3}, v));
  w.add("J_regressor", NpyArray::from_float64({55, 4}, jr));
  w.add("kintree_table", NpyArray::from_int64({2, 1}, {0, 0}));
  const std::string path = test::write_text(test::temp_dir() + "/SMPLX_NEUTRAL.npz", w.to_bytes());
  const RestSkeleton sk = load_smplx_model_skeleton(path);
  for (int j = 0; j < 55; ++j)
    for (int c = 0; c < 3; ++c)
      CHECK(sk.joints[j][c] == Approx(0.5 * v[3 * (j % 4) + c] + 0.5 * v[3 * ((j + 1) % 4) + c]));
  CHECK(sk.source.find("SMPLX_NEUTRAL.npz") != std::string::npos);

  NpzWriter bad;
  bad.add("v_template", NpyArray::from_float64({4, 3}, v));
  bad.add("J_regressor", NpyArray::from_float64({24, 4}, std::vector<double>(96, 0.0)));
  check_input_error([&] { rest_skeleton_from_smplx_model(bad.to_bytes(), "smpl.npz"); },
                    {"smpl.npz: J_regressor", ">=55"});
  NpzWriter none;
  none.add("J_regressor", NpyArray::from_float64({55, 4}, jr));
  check_input_error([&] { rest_skeleton_from_smplx_model(none.to_bytes(), "m.npz"); },
                    {"m.npz", "missing array \"v_template\""});
  check_input_error(
      [] { parse_rest_skeleton_csv("index,name,parent,x,y,z\n0,hips,-1,0,0,0\n", "t.csv"); },
      {"t.csv", "line 2", "expected pelvis"});
}
