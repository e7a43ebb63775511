#include "host/motion/rest_skeleton.h"

#include <cmath>
#include <sstream>
#include <vector>

#include "host/common/message.h"

namespace sigcl::motion {

extern const char* const kSmplxNeutralJointsCsv;  // generated from data/ by CMakeLists.txt

namespace {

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
  if (used != s.size() || !std::isfinite(v))
    fail_input(where, "expected a finite number, got " + quoted(s));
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
        fail_input(where, "expected the header index,name,parent,x,y,z");
      header = true;
      continue;
    }
    if (cells.size() != 6)
      fail_input(where, "expected 6 columns, got " + std::to_string(cells.size()));
    const double idx = number(cells[0], where);
    const int j = static_cast<int>(idx);
    if (idx != j || j < 0 || j >= kJoints)
      fail_input(where, "joint index " + cells[0] + " is not in 0..54");
    if (seen[j]) fail_input(where, "joint " + cells[0] + " appears twice");
    if (cells[1] != joint_names()[j])
      fail_input(where, "joint " + cells[0] + " is " + quoted(cells[1]) + ", expected " +
                            joint_names()[j]);
    if (number(cells[2], where) != joint_parents()[j])
      fail_input(where, "parent of " + cells[1] + " is " + cells[2] + ", expected " +
                            std::to_string(joint_parents()[j]));
    sk.joints[j] = {number(cells[3], where), number(cells[4], where), number(cells[5], where)};
    seen[j] = true;
  }
  for (int j = 0; j < kJoints; ++j)
    if (!seen[j]) fail_input(origin, std::string("missing joint ") + joint_names()[j]);
  return sk;
}

const RestSkeleton& neutral_rest_skeleton() {
  static const RestSkeleton sk = parse_rest_skeleton_csv(
      kSmplxNeutralJointsCsv, "data/smplx_neutral_joints.csv (neutral SMPL-X, derived)");
  return sk;
}

}  // namespace sigcl::motion
