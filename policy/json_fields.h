// One JSON object's fields, each read with a one-line InputError that names the source
// ("recipe.json: lacks 'epochs'", "recipe.json: 'epochs' is not a non-negative integer"): the
// recipe files of gos table (policy/table.h) and gos recipe (policy/recipe.h).
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

namespace gos {

class JsonFields {
 public:
  // Throws InputError("<source_name>: not a JSON object").
  JsonFields(const std::string& text, std::string source_name);

  std::string Text(const char* key) const;
  int64_t NonNegativeInt(const char* key) const;
  double PositiveNumber(const char* key) const;
  bool Bool(const char* key) const;

 private:
  const nlohmann::ordered_json& Field(const char* key) const;

  nlohmann::ordered_json json_;
  std::string source_name_;
};

}  // namespace gos
