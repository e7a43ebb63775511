#include "host/io/bvh.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include "host/io/atomic_file.h"
#include "host/io/input_file.h"

namespace sigcl::io {
namespace {

using motion::kJoints;
using motion::Mat3;
using motion::Vec3;

constexpr double kDeg = 180.0 / M_PI;

std::vector<std::vector<int>> children_of() {
  std::vector<std::vector<int>> kids(kJoints);
  for (int j = 1; j < kJoints; ++j) kids[motion::joint_parents()[j]].push_back(j);
  return kids;
}

std::string fmt(const char* f, double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, v == 0 ? 0.0 : v);  // no "-0.000000"
  return buf;
}

void write_joint(std::ostream& out, const motion::RestSkeleton& sk,
                 const std::vector<std::vector<int>>& kids, int j, int depth,
                 std::vector<int>& order) {
  const std::string pad(2 * depth, ' ');
  const int p = motion::joint_parents()[j];
  const Vec3 off = p < 0
                       ? Vec3{0, 0, 0}
                       : Vec3{sk.joints[j][0] - sk.joints[p][0], sk.joints[j][1] - sk.joints[p][1],
                              sk.joints[j][2] - sk.joints[p][2]};
  out << pad << (p < 0 ? "ROOT " : "JOINT ") << motion::joint_names()[j] << "\n" << pad << "{\n";
  out << pad << "  OFFSET " << fmt("%.6f", off[0]) << " " << fmt("%.6f", off[1]) << " "
      << fmt("%.6f", off[2]) << "\n";
  out << pad
      << (p < 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n"
                : "  CHANNELS 3 Zrotation Yrotation Xrotation\n");
  order.push_back(j);
  for (int c : kids[j]) write_joint(out, sk, kids, c, depth + 1, order);
  if (kids[j].empty()) {
    // A leaf's end continues its bone by half its length (a fixed stub for the root's children
    // would point anywhere); Blender draws the last bone towards it.
    const Vec3 tip{0.5 * off[0], 0.5 * off[1], 0.5 * off[2]};
    out << pad << "  End Site\n"
        << pad << "  {\n"
        << pad << "    OFFSET " << fmt("%.6f", tip[0]) << " " << fmt("%.6f", tip[1]) << " "
        << fmt("%.6f", tip[2]) << "\n"
        << pad << "  }\n";
  }
  out << pad << "}\n";
}

// Adds whole turns to `a` so it lies within 180° of `prev`: the same rotation, smooth curves.
double unwrap(double a, double prev) {
  while (a - prev > 180) a -= 360;
  while (a - prev < -180) a += 360;
  return a;
}

// ---- parsing

struct Tokens {
  std::vector<std::pair<std::string, int>> items;  // token, line
  std::size_t pos = 0;
  const std::string* origin;

  bool done() const { return pos >= items.size(); }
  // Errors are about the token just read (or, at the end, the last one).
  int line() const { return items.empty() ? 1 : items[pos == 0 ? 0 : pos - 1].second; }
  [[noreturn]] void fail(const std::string& what) const {
    fail_input(*origin, "line " + std::to_string(line()) + ": " + what);
  }
  const std::string& next(const char* expected) {
    if (done()) fail(std::string("unexpected end of file, expected ") + expected);
    return items[pos++].first;
  }
  void expect(const std::string& word) {
    const std::string& t = next(word.c_str());
    if (t != word) fail("expected " + io::quoted(word) + ", got " + io::quoted(t));
  }
  double number(const char* what) {
    const std::string& t = next(what);
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || !std::isfinite(v))
      fail(std::string("expected ") + what + " (a finite number), got " + io::quoted(t));
    return v;
  }
};

void parse_joint(Tokens& tk, BvhFile& f, int parent) {
  if (f.joints.size() >= kMaxBvhJoints)
    tk.fail("more than " + std::to_string(kMaxBvhJoints) + " joints");
  BvhJoint j;
  j.name = tk.next("a joint name");
  j.parent = parent;
  tk.expect("{");
  tk.expect("OFFSET");
  for (int c = 0; c < 3; ++c) j.offset[c] = tk.number("an OFFSET coordinate");
  tk.expect("CHANNELS");
  const double n = tk.number("a channel count");
  if (n != std::floor(n) || n < 0 || n > 6) tk.fail("channel count must be 0..6");
  static const char* kValid[] = {"Xposition", "Yposition", "Zposition",
                                 "Xrotation", "Yrotation", "Zrotation"};
  for (int c = 0; c < static_cast<int>(n); ++c) {
    const std::string& ch = tk.next("a channel name");
    bool ok = false;
    for (const char* v : kValid) ok = ok || ch == v;
    if (!ok) tk.fail("unknown channel " + io::quoted(ch));
    j.channels.push_back(ch);
  }
  f.channel_count += static_cast<int>(n);
  const int self = static_cast<int>(f.joints.size());
  f.joints.push_back(j);
  while (true) {
    const std::string& t = tk.next("JOINT, End Site or }");
    if (t == "}") return;
    if (t == "JOINT") {
      parse_joint(tk, f, self);
    } else if (t == "End") {
      tk.expect("Site");
      tk.expect("{");
      tk.expect("OFFSET");
      for (int c = 0; c < 3; ++c) tk.number("an End Site OFFSET coordinate");
      tk.expect("}");
      f.joints[self].has_end_site = true;
    } else {
      tk.fail("expected JOINT, End Site or }, got " + io::quoted(t));
    }
  }
}

}  // namespace

Mat3 bvh_zyx_to_matrix(double z_deg, double y_deg, double x_deg) {
  const double z = z_deg / kDeg, y = y_deg / kDeg, x = x_deg / kDeg;
  const Mat3 rz{std::cos(z), -std::sin(z), 0, std::sin(z), std::cos(z), 0, 0, 0, 1};
  const Mat3 ry{std::cos(y), 0, std::sin(y), 0, 1, 0, -std::sin(y), 0, std::cos(y)};
  const Mat3 rx{1, 0, 0, 0, std::cos(x), -std::sin(x), 0, std::sin(x), std::cos(x)};
  return motion::multiply(rz, motion::multiply(ry, rx));
}

Vec3 matrix_to_bvh_zyx(const Mat3& r) {
  // R = Rz·Ry·Rx: R20 = −sin y, R21 = cos y sin x, R22 = cos y cos x, R10 = sin z cos y, R00 = cos
  // z cos y.
  const double sy = std::max(-1.0, std::min(1.0, -r[6]));
  const double y = std::asin(sy);
  double x, z;
  if (std::fabs(sy) < 1 - 1e-9) {
    x = std::atan2(r[7], r[8]);
    z = std::atan2(r[3], r[0]);
  } else {  // gimbal lock: only x ± z is defined; put it all in x
    z = 0;
    x = std::atan2(-r[5], r[4]);
  }
  return {z * kDeg, y * kDeg, x * kDeg};
}

std::string format_bvh(const motion::RestSkeleton& sk, const motion::PoseTrack& m, double fps) {
  std::ostringstream out;
  out << "HIERARCHY\n";
  const auto kids = children_of();
  std::vector<int> order;
  write_joint(out, sk, kids, 0, 0, order);
  out << "MOTION\nFrames: " << m.n_frames << "\nFrame Time: " << fmt("%.8f", 1.0 / fps) << "\n";
  std::vector<Vec3> prev(kJoints, Vec3{0, 0, 0});
  std::string line;
  for (int t = 0; t < m.n_frames; ++t) {
    line.clear();
    const double* tr = &m.trans[3 * static_cast<std::size_t>(t)];
    for (int c = 0; c < 3; ++c) line += fmt("%.6f", sk.joints[0][c] + tr[c]) + " ";
    for (int j : order) {
      const double* a = &m.poses[static_cast<std::size_t>(t) * motion::kPoseWidth + 3 * j];
      Vec3 e = matrix_to_bvh_zyx(motion::axis_angle_to_matrix({a[0], a[1], a[2]}));
      for (int c = 0; c < 3; ++c) {
        if (t > 0) e[c] = unwrap(e[c], prev[j][c]);
        line += fmt("%.5f", e[c]) + " ";
      }
      prev[j] = e;
    }
    line.back() = '\n';
    out << line;
  }
  return out.str();
}

void write_bvh(const std::string& path, const motion::RestSkeleton& sk, const motion::PoseTrack& m,
               double fps) {
  write_file_atomic(path, format_bvh(sk, m, fps));
}

BvhFile parse_bvh(const std::string& text, const std::string& origin) {
  Tokens tk;
  tk.origin = &origin;
  int line = 1;
  for (std::size_t i = 0; i < text.size();) {
    if (text[i] == '\n') ++line;
    if (std::isspace(static_cast<unsigned char>(text[i]))) {
      ++i;
      continue;
    }
    std::size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (tk.items.size() >= kMaxBvhValues) fail_input(origin, "too many values");
    tk.items.emplace_back(text.substr(i, j - i), line);
    i = j;
  }
  BvhFile f;
  if (tk.done()) fail_input(origin, "empty file, expected a BVH");
  tk.expect("HIERARCHY");
  tk.expect("ROOT");
  parse_joint(tk, f, -1);
  tk.expect("MOTION");
  tk.expect("Frames:");
  const double frames = tk.number("the frame count");
  if (frames < 0 || frames != std::floor(frames) ||
      frames * std::max(1, f.channel_count) > kMaxBvhValues)
    tk.fail("frame count must be a whole number with at most " + std::to_string(kMaxBvhValues) +
            " values");
  f.frames = static_cast<int>(frames);
  tk.expect("Frame");
  tk.expect("Time:");
  f.frame_time = tk.number("the frame time");
  if (!(f.frame_time > 0)) tk.fail("frame time must be positive");
  const std::size_t n = static_cast<std::size_t>(f.frames) * f.channel_count;
  f.values.reserve(n);
  for (std::size_t i = 0; i < n; ++i) f.values.push_back(tk.number("a channel value"));
  if (!tk.done())
    tk.fail("extra values after " + std::to_string(f.frames) + " frames of " +
            std::to_string(f.channel_count) + " channels");
  return f;
}

}  // namespace sigcl::io
