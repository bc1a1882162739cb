#pragma once
// Strict reading of one JSON object of a file the user brings (scene files, dataset
// manifests): every read names the file and its key path ("objects[2].transform.scale") in
// errors, numbers are checked for type, finiteness and range, and finish() refuses keys
// nobody read, so a misspelt key is an error instead of a silently ignored setting.
#include <nlohmann/json_fwd.hpp>

#include <set>
#include <string>
#include <vector>

#include "core/math/vec3.h"

namespace brt {

class JsonFields {
 public:
  // Throws unless `value` is an object.
  JsonFields(const nlohmann::json& value, std::string file, std::string path);

  bool has(const std::string& key) const;
  double number(const std::string& key);
  double number(const std::string& key, double fallback);
  int integer(const std::string& key);
  int integer(const std::string& key, int fallback);
  bool boolean(const std::string& key, bool fallback);
  std::string string(const std::string& key);
  std::string string(const std::string& key, const std::string& fallback);
  std::vector<std::string> string_list(const std::string& key);
  Vec3 vec3(const std::string& key);
  Vec3 vec3(const std::string& key, Vec3 fallback);
  Rgb rgb(const std::string& key, Rgb fallback);
  // Two positive integers, e.g. a resolution.
  void int_pair(const std::string& key, int& a, int& b);
  // Two finite numbers.
  void number_pair(const std::string& key, double& a, double& b);
  JsonFields object(const std::string& key);
  // The object at index i of an array read by array(key), with path key[i].
  JsonFields element(const std::string& key, std::size_t i);
  const nlohmann::json& array(const std::string& key);
  // The raw value, marked as read.
  const nlohmann::json& raw(const std::string& key);

  std::string path_of(const std::string& key) const;
  const std::string& file() const { return file_; }
  [[noreturn]] void fail(const std::string& key, const std::string& expectation) const;
  // Throws naming the first key that was never read.
  void finish() const;

 private:
  const nlohmann::json& get(const std::string& key);
  const nlohmann::json& value_;
  std::string file_, path_;
  std::set<std::string> read_;
};

}  // namespace brt
