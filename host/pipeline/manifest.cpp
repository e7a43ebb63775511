#include "host/pipeline/manifest.h"

#include <filesystem>
#include <sstream>

#include "host/common/error.h"
#include "host/io/input_file.h"
#include "host/io/json_input.h"

namespace sigcl::pipeline {
namespace {

const char* const kKeys[] = {"audio", "words", "tags", "tagged_transcript", "global_embedding",
                             "name", "utterance", "bvh"};

std::string resolve(const std::string& base, const std::string& p) {
  const std::filesystem::path path(p);
  return path.is_absolute() ? p : (std::filesystem::path(base) / path).string();
}

}  // namespace

std::vector<UtteranceFiles> parse_manifest(const std::string& text, const std::string& origin,
                                           const std::string& base_dir,
                                           const std::string& out_dir) {
  std::vector<UtteranceFiles> out;
  std::istringstream lines(text);
  int line_no = 0;
  for (std::string line; std::getline(lines, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    if (out.size() >= kMaxManifestLines)
      throw InputError(origin + ": more than " + std::to_string(kMaxManifestLines) + " utterances");
    const std::string where = origin + ": line " + std::to_string(line_no);
    const nlohmann::json doc = io::parse_json(line, where);
    const io::JsonField f(doc, where);
    if (!f.is_object()) f.fail("a JSON object per line");
    for (const auto& [key, value] : doc.items()) {
      bool known = false;
      for (const char* k : kKeys) known |= key == k;
      if (!known) throw InputError(where + ": unknown field '" + key + "'");
    }
    UtteranceFiles u;
    u.where = where;
    u.audio = resolve(base_dir, f.at("audio").as_string());
    u.words = resolve(base_dir, f.at("words").as_string());
    if (f.has("tags")) u.tags = resolve(base_dir, f.at("tags").as_string());
    if (f.has("tagged_transcript"))
      u.tagged_transcript = resolve(base_dir, f.at("tagged_transcript").as_string());
    if (f.has("global_embedding"))
      u.global_embedding = resolve(base_dir, f.at("global_embedding").as_string());
    const std::string name = f.has("name") ? f.at("name").as_string()
                                           : std::filesystem::path(u.audio).stem().string();
    if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
      throw InputError(where + ": name '" + name + "' must be a plain file name");
    u.out = (std::filesystem::path(out_dir) / (name + ".npz")).string();
    if (f.has("bvh")) {
      if (!doc["bvh"].is_boolean()) f.at("bvh").fail("true or false");
      if (doc["bvh"].get<bool>()) u.bvh = (std::filesystem::path(out_dir) / (name + ".bvh")).string();
    }
    if (f.has("utterance")) {
      const auto id = f.at("utterance").as_integer();
      if (id < 0 || id > 0xffffffffLL) f.at("utterance").fail("an id in [0, 2^32)");
      u.utterance_id = static_cast<std::uint32_t>(id);
    }
    out.push_back(std::move(u));
  }
  if (out.empty()) throw InputError(origin + ": the manifest lists no utterances");
  return out;
}

std::vector<UtteranceFiles> load_manifest(const std::string& path, const std::string& out_dir) {
  const std::string base = std::filesystem::path(path).parent_path().string();
  return parse_manifest(io::read_input_file(path), path, base.empty() ? "." : base, out_dir);
}

}  // namespace sigcl::pipeline
