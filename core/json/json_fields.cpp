#include "core/json/json_fields.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "core/util/error.h"

namespace brt {

JsonFields::JsonFields(const nlohmann::json& value, std::string file, std::string path)
    : value_(value), file_(std::move(file)), path_(std::move(path)) {
  if (!value_.is_object()) throw Error(file_ + ": " + (path_.empty() ? "top level" : path_) + ": expected an object");
}

std::string JsonFields::path_of(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void JsonFields::fail(const std::string& key, const std::string& expectation) const {
  throw Error(file_ + ": " + path_of(key) + ": " + expectation);
}

bool JsonFields::has(const std::string& key) const { return value_.contains(key); }

const nlohmann::json& JsonFields::get(const std::string& key) {
  if (!value_.contains(key)) fail(key, "missing (required)");
  read_.insert(key);
  return value_.at(key);
}

const nlohmann::json& JsonFields::raw(const std::string& key) { return get(key); }

double JsonFields::number(const std::string& key) {
  const nlohmann::json& v = get(key);
  if (!v.is_number()) fail(key, "expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(key, "expected a finite number");
  return d;
}

double JsonFields::number(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

namespace {

// An integer value that fits an int (nlohmann's get<int> would wrap 2^32 + 16 to 16).
bool as_int(const nlohmann::json& v, int& out) {
  if (v.is_number_unsigned()) {
    if (v.get<std::uint64_t>() > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) return false;
  } else if (v.is_number_integer()) {
    const std::int64_t i = v.get<std::int64_t>();
    if (i < std::numeric_limits<int>::min() || i > std::numeric_limits<int>::max()) return false;
  } else {
    return false;
  }
  out = static_cast<int>(v.get<std::int64_t>());
  return true;
}

}  // namespace

int JsonFields::integer(const std::string& key) {
  int out = 0;
  if (!as_int(get(key), out))
    fail(key, fmt::format("expected an integer in {}..{}", std::numeric_limits<int>::min(),
                          std::numeric_limits<int>::max()));
  return out;
}

int JsonFields::integer(const std::string& key, int fallback) { return has(key) ? integer(key) : fallback; }

bool JsonFields::boolean(const std::string& key, bool fallback) {
  if (!has(key)) return fallback;
  const nlohmann::json& v = get(key);
  if (!v.is_boolean()) fail(key, "expected true or false");
  return v.get<bool>();
}

std::string JsonFields::string(const std::string& key) {
  const nlohmann::json& v = get(key);
  if (!v.is_string()) fail(key, "expected a string");
  return v.get<std::string>();
}

std::string JsonFields::string(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::vector<std::string> JsonFields::string_list(const std::string& key) {
  const nlohmann::json& v = get(key);
  std::vector<std::string> out;
  if (v.is_array())
    for (const nlohmann::json& e : v)
      if (e.is_string()) out.push_back(e.get<std::string>());
  if (!v.is_array() || out.size() != v.size()) fail(key, "expected an array of strings");
  return out;
}

Vec3 JsonFields::vec3(const std::string& key) {
  const nlohmann::json& v = get(key);
  if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers");
  double c[3];
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) fail(key, "expected an array of 3 numbers");
    c[i] = v[i].get<double>();
    if (!std::isfinite(c[i])) fail(key, "expected an array of 3 finite numbers");
  }
  return {c[0], c[1], c[2]};
}

Vec3 JsonFields::vec3(const std::string& key, Vec3 fallback) { return has(key) ? vec3(key) : fallback; }

Rgb JsonFields::rgb(const std::string& key, Rgb fallback) {
  if (!has(key)) return fallback;
  const Vec3 v = vec3(key);
  if (!(v.x >= 0 && v.y >= 0 && v.z >= 0)) fail(key, "expected 3 non-negative numbers (linear RGB)");
  return {v.x, v.y, v.z};
}

void JsonFields::int_pair(const std::string& key, int& a, int& b) {
  const nlohmann::json& v = get(key);
  if (!v.is_array() || v.size() != 2 || !as_int(v[0], a) || !as_int(v[1], b) || a < 1 || b < 1)
    fail(key, "expected an array of 2 positive integers");
}

void JsonFields::number_pair(const std::string& key, double& a, double& b) {
  const nlohmann::json& v = get(key);
  if (!v.is_array() || v.size() != 2 || !v[0].is_number() || !v[1].is_number())
    fail(key, "expected an array of 2 numbers");
  a = v[0].get<double>();
  b = v[1].get<double>();
  if (!std::isfinite(a) || !std::isfinite(b)) fail(key, "expected an array of 2 finite numbers");
}

JsonFields JsonFields::object(const std::string& key) { return JsonFields(get(key), file_, path_of(key)); }

JsonFields JsonFields::element(const std::string& key, std::size_t i) {
  return JsonFields(get(key).at(i), file_, fmt::format("{}[{}]", path_of(key), i));
}

const nlohmann::json& JsonFields::array(const std::string& key) {
  const nlohmann::json& v = get(key);
  if (!v.is_array()) fail(key, "expected an array");
  return v;
}

void JsonFields::finish() const {
  for (auto it = value_.begin(); it != value_.end(); ++it)
    if (!read_.count(it.key())) fail(it.key(), "unknown key");
}

}  // namespace brt
