#include "host/io/json_input.h"

#include <cmath>

#include "host/io/input_file.h"

namespace sigcl::io {
namespace {

struct TooDeep {};

const char* type_name(const nlohmann::json& v) {
  switch (v.type()) {
    case nlohmann::json::value_t::null: return "null";
    case nlohmann::json::value_t::object: return "an object";
    case nlohmann::json::value_t::array: return "an array";
    case nlohmann::json::value_t::string: return "a string";
    case nlohmann::json::value_t::boolean: return "a boolean";
    case nlohmann::json::value_t::number_float: return "a number";
    case nlohmann::json::value_t::number_integer:
    case nlohmann::json::value_t::number_unsigned: return "an integer";
    default: return "an unsupported value";
  }
}

}  // namespace

nlohmann::json parse_json(std::string_view text, const std::string& origin) {
  if (text.size() > kMaxJsonBytes)
    fail_input(origin, "JSON text is " + std::to_string(text.size()) +
                           " bytes, more than the limit of " + std::to_string(kMaxJsonBytes));
  // The callback sees every value with its depth; refusing deep documents keeps every later
  // recursive walk (dump, destruction) bounded.
  // `depth` counts the containers around the event: an object or array opened at depth 64 is
  // the 65th level.
  const nlohmann::json::parser_callback_t limit_depth =
      [](int depth, nlohmann::json::parse_event_t event, nlohmann::json&) {
        const bool opens = event == nlohmann::json::parse_event_t::object_start ||
                           event == nlohmann::json::parse_event_t::array_start;
        if (opens && depth >= kMaxJsonDepth) throw TooDeep{};
        return true;
      };
  try {
    return nlohmann::json::parse(text.begin(), text.end(), limit_depth);
  } catch (const TooDeep&) {
    fail_input(origin, "JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
  } catch (const nlohmann::json::parse_error& e) {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 1, column 2: ..." -> from "line".
    const auto at = what.find("line ");
    fail_input(origin, "invalid JSON: " + (at == std::string::npos ? what : what.substr(at)));
  } catch (const nlohmann::json::exception& e) {  // e.g. a number too large for a double
    std::string what = e.what();
    const auto at = what.find("] ");
    fail_input(origin, "invalid JSON: " + (at == std::string::npos ? what : what.substr(at + 2)));
  }
}

void JsonField::fail(const std::string& expected) const {
  fail_input(*origin_, (path_.empty() ? std::string("top level") : path_) + ": expected " +
                           expected + ", got " + type_name(*value_));
}

JsonField JsonField::at(const char* key) const {
  if (!value_->is_object()) fail("an object with \"" + std::string(key) + "\"");
  const auto it = value_->find(key);
  if (it == value_->end())
    fail_input(*origin_,
               (path_.empty() ? std::string() : path_ + ": ") + "missing \"" + key + "\"");
  return JsonField(*it, *origin_, path_.empty() ? std::string(key) : path_ + "." + key);
}

JsonField JsonField::at(std::size_t i) const {
  return JsonField((*value_)[i], *origin_, path_ + "[" + std::to_string(i) + "]");
}

std::size_t JsonField::array_size(std::size_t max_items) const {
  if (!value_->is_array()) fail("an array");
  if (value_->size() > max_items)
    fail_input(*origin_, (path_.empty() ? std::string("top level") : path_) + ": " +
                             std::to_string(value_->size()) + " entries, more than the limit of " +
                             std::to_string(max_items));
  return value_->size();
}

std::string JsonField::as_string() const {
  if (!value_->is_string()) fail("a string");
  return value_->get<std::string>();
}

double JsonField::as_number() const {
  if (!value_->is_number()) fail("a number");
  const double v = value_->get<double>();
  if (!std::isfinite(v)) fail("a finite number");
  return v;
}

std::int64_t JsonField::as_integer() const {
  if (value_->is_number_integer()) return value_->get<std::int64_t>();
  if (value_->is_number_unsigned()) {
    const auto u = value_->get<std::uint64_t>();
    if (u <= static_cast<std::uint64_t>(INT64_MAX)) return static_cast<std::int64_t>(u);
  }
  if (value_->is_number_float()) {
    const double v = value_->get<double>();
    if (std::isfinite(v) && v == std::floor(v) && std::fabs(v) < 9.0e15)
      return static_cast<std::int64_t>(v);
  }
  fail("an integer");
}

std::string JsonField::as_id() const {
  if (value_->is_string()) return value_->get<std::string>();
  if (value_->is_number_integer() || value_->is_number_unsigned())
    return std::to_string(as_integer());
  fail("a string or an integer");
}

}  // namespace sigcl::io
