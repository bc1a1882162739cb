#include "renderer/scene/json_fields.h"

#include <cmath>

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

int JsonFields::integer(const std::string& key, int fallback) {
  if (!has(key)) return fallback;
  const nlohmann::json& v = get(key);
  if (!v.is_number_integer()) fail(key, "expected an integer");
  return v.get<int>();
}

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

Vec3 JsonFields::vec3(const std::string& key) {
  const nlohmann::json& v = get(key);
  if (!v.is_array() || v.size() != 3) fail(key, "expected an array of 3 numbers");
  double c[3];
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) fail(key, "expected an array of 3 numbers");
    c[i] = v[i].get<double>();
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
  if (!v.is_array() || v.size() != 2 || !v[0].is_number_integer() || !v[1].is_number_integer() ||
      v[0].get<int>() < 1 || v[1].get<int>() < 1)
    fail(key, "expected an array of 2 positive integers");
  a = v[0].get<int>();
  b = v[1].get<int>();
}

JsonFields JsonFields::object(const std::string& key) { return JsonFields(get(key), file_, path_of(key)); }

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
