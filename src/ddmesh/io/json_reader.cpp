#include "ddmesh/io/json_reader.hpp"

#include <cmath>

#include "ddmesh/core/error.hpp"

namespace ddmesh {

JsonReader::JsonReader(const nlohmann::json& object, std::string where)
    : j_(object), where_(std::move(where)) {
  if (!j_.is_object()) throw InputError(where_ + ": must be a JSON object, got " + j_.dump());
}

void JsonReader::fail(const char* key, const std::string& what) const {
  throw InputError(where_ + "." + key + ": " + what);
}

void JsonReader::only_keys(std::initializer_list<const char*> known,
                           std::initializer_list<const char*> also) const {
  for (const auto& [key, value] : j_.items()) {
    bool ok = false;
    for (const auto* list : {&known, &also})
      for (const char* k : *list) ok = ok || key == k;
    if (!ok) {
      std::string names;
      for (const auto* list : {&known, &also})
        for (const char* k : *list) names += (names.empty() ? "" : ", ") + std::string(k);
      throw InputError(where_ + ": unknown key '" + key + "' (known: " + names + ")");
    }
  }
}

const nlohmann::json& JsonReader::at(const char* key) const {
  if (!j_.contains(key)) fail(key, "missing");
  return j_.at(key);
}

double JsonReader::number(const char* key) const {
  const auto& v = at(key);
  if (!v.is_number()) fail(key, "must be a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(key, "must be finite");
  return x;
}

double JsonReader::number(const char* key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

double JsonReader::positive(const char* key) const {
  const double x = number(key);
  if (!(x > 0)) fail(key, "must be positive, got " + at(key).dump());
  return x;
}

double JsonReader::positive(const char* key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

int64_t JsonReader::integer(const char* key, int64_t lo, int64_t hi) const {
  const auto& v = at(key);
  if (!v.is_number_integer()) fail(key, "must be an integer, got " + v.dump());
  if (v.is_number_unsigned() && v.get<uint64_t>() > uint64_t(INT64_MAX))
    fail(key, "must be at most " + std::to_string(hi) + ", got " + v.dump());
  const int64_t x = v.get<int64_t>();
  if (x < lo || x > hi)
    fail(key,
         "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + v.dump());
  return x;
}

int64_t JsonReader::integer(const char* key, int64_t fallback, int64_t lo, int64_t hi) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

std::string JsonReader::string(const char* key, const std::string& fallback) const {
  if (!has(key)) return fallback;
  const auto& v = at(key);
  if (!v.is_string()) fail(key, "must be a string, got " + v.dump());
  return v.get<std::string>();
}

Vec3 JsonReader::vec3(const char* key, Vec3 fallback) const {
  if (!has(key)) return fallback;
  const auto& v = at(key);
  if (!v.is_array() || v.size() != 3) fail(key, "must be an array of 3 numbers, got " + v.dump());
  Vec3 out;
  for (int i = 0; i < 3; ++i) {
    if (!v[i].is_number()) fail(key, "must be an array of 3 numbers, got " + v.dump());
    out[i] = v[i].get<double>();
  }
  if (!is_finite(out)) fail(key, "must be finite");
  return out;
}

JsonReader JsonReader::child(const char* key) const {
  return JsonReader(at(key), where_ + "." + key);
}

}  // namespace ddmesh
