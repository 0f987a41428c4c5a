#include "policy/json_fields.h"

#include <utility>

#include "base/error.h"

namespace gos {

JsonFields::JsonFields(const std::string& text, std::string source_name)
    : json_(nlohmann::ordered_json::parse(text, nullptr, /*allow_exceptions=*/false)),
      source_name_(std::move(source_name)) {
  if (!json_.is_object()) throw InputError(source_name_ + ": not a JSON object");
}

const nlohmann::ordered_json& JsonFields::Field(const char* key) const {
  if (!json_.contains(key)) throw InputError(source_name_ + ": lacks '" + key + "'");
  return json_.at(key);
}

std::string JsonFields::Text(const char* key) const {
  if (!Field(key).is_string()) throw InputError(source_name_ + ": '" + key + "' is not text");
  return Field(key).get<std::string>();
}

int64_t JsonFields::NonNegativeInt(const char* key) const {
  if (!Field(key).is_number_integer() || Field(key).get<int64_t>() < 0) {
    throw InputError(source_name_ + ": '" + key + "' is not a non-negative integer");
  }
  return Field(key).get<int64_t>();
}

double JsonFields::PositiveNumber(const char* key) const {
  if (!Field(key).is_number() || !(Field(key).get<double>() > 0)) {
    throw InputError(source_name_ + ": '" + key + "' is not a positive number");
  }
  return Field(key).get<double>();
}

bool JsonFields::Bool(const char* key) const {
  if (!Field(key).is_boolean())
    throw InputError(source_name_ + ": '" + key + "' is not true/false");
  return Field(key).get<bool>();
}

}  // namespace gos
