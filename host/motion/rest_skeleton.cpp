#include "host/motion/rest_skeleton.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "host/io/input_file.h"
#include "host/io/npz.h"

namespace sigcl::motion {

extern const char* const kSmplxNeutralJointsCsv;  // generated from data/ by CMakeLists.txt

namespace {

constexpr std::size_t kMaxModelVertices = 1 << 20;

std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) {
    while (!cell.empty() && (cell.back() == ' ' || cell.back() == '\r')) cell.pop_back();
    while (!cell.empty() && cell.front() == ' ') cell.erase(0, 1);
    cells.push_back(cell);
  }
  return cells;
}

double number(const std::string& s, const std::string& where) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || !std::isfinite(v)) io::fail_input(where, "expected a finite number, got " + io::quoted(s));
  return v;
}

}  // namespace

RestSkeleton parse_rest_skeleton_csv(const std::string& text, const std::string& origin) {
  RestSkeleton sk;
  sk.source = origin;
  std::array<bool, kJoints> seen{};
  std::istringstream in(text);
  std::string line;
  bool header = false;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    const std::string where = origin + ": line " + std::to_string(line_no);
    const auto cells = split_csv(line);
    if (!header) {
      if (cells != std::vector<std::string>{"index", "name", "parent", "x", "y", "z"})
        io::fail_input(where, "expected the header index,name,parent,x,y,z");
      header = true;
      continue;
    }
    if (cells.size() != 6) io::fail_input(where, "expected 6 columns, got " + std::to_string(cells.size()));
    const double idx = number(cells[0], where);
    const int j = static_cast<int>(idx);
    if (idx != j || j < 0 || j >= kJoints) io::fail_input(where, "joint index " + cells[0] + " is not in 0..54");
    if (seen[j]) io::fail_input(where, "joint " + cells[0] + " appears twice");
    if (cells[1] != joint_names()[j])
      io::fail_input(where, "joint " + cells[0] + " is " + io::quoted(cells[1]) + ", expected " + joint_names()[j]);
    if (number(cells[2], where) != joint_parents()[j])
      io::fail_input(where, "parent of " + cells[1] + " is " + cells[2] + ", expected " +
                                std::to_string(joint_parents()[j]));
    sk.joints[j] = {number(cells[3], where), number(cells[4], where), number(cells[5], where)};
    seen[j] = true;
  }
  for (int j = 0; j < kJoints; ++j)
    if (!seen[j]) io::fail_input(origin, std::string("missing joint ") + joint_names()[j]);
  return sk;
}

const RestSkeleton& neutral_rest_skeleton() {
  static const RestSkeleton sk =
      parse_rest_skeleton_csv(kSmplxNeutralJointsCsv, "data/smplx_neutral_joints.csv (neutral SMPL-X, derived)");
  return sk;
}

RestSkeleton rest_skeleton_from_smplx_model(std::string bytes, const std::string& origin) {
  const io::NpzReader npz = io::NpzReader::from_bytes(std::move(bytes), origin);
  const io::NpyArray vt = npz.get("v_template");
  if (vt.shape.size() != 2 || vt.shape[1] != 3 || vt.shape[0] == 0 || vt.shape[0] > kMaxModelVertices)
    io::fail_input(vt.origin, "expected [V, 3] vertices, got shape " + vt.shape_text());
  const std::size_t n_vertices = vt.shape[0];
  const io::NpyArray jr = npz.get("J_regressor");
  if (jr.shape.size() != 2 || jr.shape[0] < static_cast<std::size_t>(kJoints) || jr.shape[1] != n_vertices)
    io::fail_input(jr.origin, "expected [>=55, " + std::to_string(n_vertices) + "] (a dense joint regressor over " +
                                  "v_template's vertices), got shape " + jr.shape_text());
  const std::vector<double> v = vt.as_float64();
  const std::vector<double> w = jr.as_float64();
  RestSkeleton sk;
  sk.source = origin + " (J_regressor . v_template)";
  for (int j = 0; j < kJoints; ++j) {
    Vec3 p{0, 0, 0};
    for (std::size_t k = 0; k < n_vertices; ++k) {
      const double wk = w[static_cast<std::size_t>(j) * n_vertices + k];
      if (wk == 0) continue;
      for (int c = 0; c < 3; ++c) p[c] += wk * v[3 * k + c];
    }
    for (int c = 0; c < 3; ++c)
      if (!std::isfinite(p[c])) io::fail_input(origin, std::string("joint ") + joint_names()[j] + " is not finite");
    sk.joints[j] = p;
  }
  return sk;
}

RestSkeleton load_smplx_model_skeleton(const std::string& path) {
  return rest_skeleton_from_smplx_model(io::read_input_file(path), path);
}

}  // namespace sigcl::motion
