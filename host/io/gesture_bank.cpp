#include "host/io/gesture_bank.h"

#include <algorithm>
#include <filesystem>
#include <unordered_set>

#include "host/io/input_file.h"
#include "host/io/json_input.h"
#include "host/motion/skeleton.h"

namespace fs = std::filesystem;

namespace sigcl::io {
namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] =
          std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// `file` resolved under `folder`, refused when it is absolute, climbs out with "..", or is a
// link leading outside: a bank is a self-contained folder a user may have downloaded.
std::string resolve_inside(const std::string& folder, const std::string& file,
                           const std::string& where) {
  const fs::path rel(file);
  if (file.empty() || rel.is_absolute())
    fail_input(where, "expected a path relative to the bank folder, got " + io::quoted(file));
  for (const auto& part : rel)
    if (part == "..") fail_input(where, "path " + io::quoted(file) + " leaves the bank folder");
  std::error_code ec;
  fs::path root = fs::weakly_canonical(fs::path(folder), ec);
  if (root.filename().empty()) root = root.parent_path();  // "bank/" iterates with a trailing ""
  const fs::path full = fs::weakly_canonical(fs::path(folder) / rel, ec);
  if (ec) fail_input(where, "cannot resolve " + io::quoted(file) + ": " + ec.message());
  const auto mismatch = std::mismatch(root.begin(), root.end(), full.begin(), full.end());
  if (mismatch.first != root.end())
    fail_input(where, "path " + io::quoted(file) + " leads outside the bank folder");
  return (fs::path(folder) / rel).string();
}

}  // namespace

std::string gesture_key(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '\'' || c == '"') continue;
    if (c == '_' || std::isspace(static_cast<unsigned char>(c))) {
      if (!out.empty() && out.back() != ' ') out += ' ';
      continue;
    }
    out += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  if (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

std::vector<int> parse_joint_mask(const std::vector<std::string>& names, const std::string& where) {
  std::vector<int> joints;
  for (const auto& n : names) {
    const int j = motion::joint_index(n);
    if (j < 0) {
      std::string best;
      std::size_t best_d = SIZE_MAX;
      for (const char* candidate : motion::joint_names()) {
        const std::size_t d = edit_distance(n, candidate);
        if (d < best_d) best_d = d, best = candidate;
      }
      fail_input(where, "unknown joint " + io::quoted(n) + " (did you mean \"" + best +
                            "\"? names as smplx's JOINT_NAMES)");
    }
    if (std::find(joints.begin(), joints.end(), j) == joints.end()) joints.push_back(j);
  }
  return joints;
}

GestureBank GestureBank::parse(const std::string& text, const std::string& folder) {
  const std::string origin = (fs::path(folder) / "bank.json").string();
  const nlohmann::json doc = parse_json(text, origin);
  const JsonField root(doc, origin);
  if (!root.is_object()) root.fail("an object with \"gestures\"");
  const JsonField list = root.at("gestures");
  const std::size_t n = list.array_size(kMaxBankGestures);
  GestureBank bank;
  bank.folder_ = folder;
  std::unordered_set<std::string> ids, names;  // gesture_key forms, for the uniqueness rule
  for (std::size_t i = 0; i < n; ++i) {
    const JsonField e = list.at(i);
    if (!e.is_object()) e.fail("an object {\"id\", \"name\", \"file\"}");
    Gesture g;
    g.id = e.at("id").as_id();
    g.name = e.at("name").as_string();
    g.file = e.at("file").as_string();
    const std::string where = origin + ": " + e.path();
    if (gesture_key(g.id).empty() || gesture_key(g.name).empty())
      fail_input(where, "id and name must not be empty");
    if (g.id.size() > kMaxGestureNameChars || g.name.size() > kMaxGestureNameChars)
      fail_input(where,
                 "id and name must be at most " + std::to_string(kMaxGestureNameChars) + " bytes");
    if (g.file.find('\0') != std::string::npos)
      fail_input(where + ".file", "the path holds a NUL character");
    g.path = resolve_inside(folder, g.file, where + ".file");
    if (e.has("mask")) {
      const JsonField m = e.at("mask");
      std::vector<std::string> names;
      const std::size_t k = m.array_size(motion::kJoints);
      for (std::size_t j = 0; j < k; ++j) names.push_back(m.at(j).as_string());
      if (names.empty()) fail_input(where + ".mask", "expected at least one joint name");
      g.mask = parse_joint_mask(names, where + ".mask");
    }
    if (!ids.insert(gesture_key(g.id)).second)
      fail_input(where, "id " + io::quoted(g.id) + " appears twice");
    if (!names.insert(gesture_key(g.name)).second)
      fail_input(where, "name " + io::quoted(g.name) + " appears twice");
    bank.gestures_.push_back(std::move(g));
  }
  return bank;
}

GestureBank GestureBank::load(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    fail_input(folder, "expected a gesture bank folder (with bank.json)");
  return parse(read_input_file((fs::path(folder) / "bank.json").string(), kMaxJsonBytes), folder);
}

const Gesture& GestureBank::find(const std::string& query, const std::string& where) const {
  const std::string q = gesture_key(query);
  // Ids first: one gesture's name may read as another's id ("2"), and a tag names ids.
  for (const auto& g : gestures_)
    if (q == gesture_key(g.id)) return g;
  for (const auto& g : gestures_)
    if (q == gesture_key(g.name) || q == gesture_key(g.id + " " + g.name)) return g;
  const auto space = q.find(' ');
  if (space != std::string::npos) {  // "1133 FIST PUNCH" with another wording of the name
    const std::string lead = q.substr(0, space), rest = q.substr(space + 1);
    for (const auto& g : gestures_)
      if (lead == gesture_key(g.id)) return g;
    for (const auto& g : gestures_)
      if (rest == gesture_key(g.name)) return g;
  }
  std::vector<std::pair<std::size_t, std::string>> near;
  for (const auto& g : gestures_) {
    const std::size_t d =
        std::min({edit_distance(q, gesture_key(g.name)), edit_distance(q, gesture_key(g.id)),
                  edit_distance(q, gesture_key(g.id + " " + g.name))});
    near.emplace_back(d, g.id + " " + g.name);
  }
  std::sort(near.begin(), near.end());
  std::string list;
  for (std::size_t i = 0; i < near.size() && i < 3; ++i)
    list += (i ? ", " : "") + io::quoted(near[i].second);
  fail_input(where, "unknown gesture " + io::quoted(query) + " in bank " + folder_ +
                        (list.empty() ? " (the bank is empty)" : "; closest: " + list));
}

MotionClip GestureBank::load_clip(const Gesture& g) const { return load_smplx_clip(g.path); }

}  // namespace sigcl::io
