#pragma once
// JSON from a user's file: parsed with a nesting limit, then read through `JsonField`, which
// names the file and the path of the value (`segments[2].words[0].start`) in every error.
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace sigcl::io {

constexpr int kMaxJsonDepth = 64;  // objects/arrays nested deeper are refused
constexpr std::size_t kMaxJsonBytes = std::size_t(64) << 20;  // 64 MiB of text

// Parses `text`; a syntax error names the line and column, too deep a nesting the depth.
nlohmann::json parse_json(std::string_view text, const std::string& origin);

// A value inside a parsed document, with where it came from. Cheap to copy (two pointers and
// the path); the document must outlive it.
class JsonField {
 public:
  JsonField(const nlohmann::json& value, const std::string& origin, std::string path = {})
      : value_(&value), origin_(&origin), path_(std::move(path)) {}

  const nlohmann::json& value() const { return *value_; }
  const std::string& path() const { return path_; }

  bool is_object() const { return value_->is_object(); }
  bool is_array() const { return value_->is_array(); }
  bool has(const char* key) const { return value_->is_object() && value_->contains(key); }

  // Member `key` of an object (error when this is not an object or the key is missing).
  JsonField at(const char* key) const;
  // Element `i` of an array.
  JsonField at(std::size_t i) const;
  // Element count of an array (error when not an array, or above `max_items`).
  std::size_t array_size(std::size_t max_items) const;

  std::string as_string() const;
  double as_number() const;  // finite
  std::int64_t as_integer() const;
  // A string, or an integer written as its decimal digits (ids that users type either way).
  std::string as_id() const;

  [[noreturn]] void fail(const std::string& expected) const;

 private:
  const nlohmann::json* value_;
  const std::string* origin_;
  std::string path_;
};

}  // namespace sigcl::io
