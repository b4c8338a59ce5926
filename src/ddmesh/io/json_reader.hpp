// ddmesh: strict reading of JSON objects: every key known, every value typed and in range,
// every error an InputError naming the file and the key.
#pragma once

#include <initializer_list>
#include <nlohmann/json.hpp>
#include <string>

#include "ddmesh/core/vec3.hpp"

namespace ddmesh {

class JsonReader {
 public:
  // `where` is the path of this object in messages, e.g. "scene.json: objects[2]".
  JsonReader(const nlohmann::json& object, std::string where);

  // Throws unless every key of the object is one of `known` or `also`.
  void only_keys(std::initializer_list<const char*> known,
                 std::initializer_list<const char*> also = {}) const;
  bool has(const char* key) const { return j_.contains(key); }
  const nlohmann::json& at(const char* key) const;  // throws when missing

  double number(const char* key) const;                   // required, finite
  double number(const char* key, double fallback) const;  // optional
  double positive(const char* key) const;                 // required, > 0
  double positive(const char* key, double fallback) const;
  int64_t integer(const char* key, int64_t lo, int64_t hi) const;
  int64_t integer(const char* key, int64_t fallback, int64_t lo, int64_t hi) const;
  std::string string(const char* key, const std::string& fallback) const;
  Vec3 vec3(const char* key, Vec3 fallback) const;
  JsonReader child(const char* key) const;  // a nested object

  [[noreturn]] void fail(const char* key, const std::string& what) const;
  const std::string& where() const { return where_; }

 private:
  const nlohmann::json& j_;
  std::string where_;
};

}  // namespace ddmesh
