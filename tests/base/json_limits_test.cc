#include "base/json_limits.h"

#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "base/error.h"

namespace gos {
namespace {

// The InputError of CheckJsonText, "" when the text passes.
std::string CheckError(const std::string& text) {
  try {
    CheckJsonText(text, "f.json");
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

TEST(JsonLimitsTest, DeepNestingIsRefusedNamingTheFileWithoutRecursion) {
  EXPECT_EQ(CheckError(std::string(64, '[') + std::string(64, ']')), "");
  EXPECT_EQ(CheckError(std::string(65, '[')), "f.json: JSON nested deeper than 64 levels (line 1)");
  // A million levels: the scan is iterative, so no stack overflow.
  EXPECT_EQ(CheckError("{\"a\":\n" + std::string(1'000'000, '[')),
            "f.json: JSON nested deeper than 64 levels (line 2)");
  std::string objects;
  for (int i = 0; i < 100; ++i) objects += "{\"k\":";
  EXPECT_NE(CheckError(objects).find("nested deeper than 64 levels"), std::string::npos);
}

TEST(JsonLimitsTest, BracketsInsideStringsDoNotCount) {
  EXPECT_EQ(CheckError("[\"" + std::string(1000, '[') + "\"]"), "");
  // An escaped quote does not end the string.
  EXPECT_EQ(
      CheckError(R"(["\"[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[[["])"),
      "");
  EXPECT_EQ(CheckError(R"(["\\", )" + std::string(70, '[')),
            "f.json: JSON nested deeper than 64 levels (line 1)");
}

TEST(JsonLimitsTest, NumbersBeyondADoubleAreRefused) {
  EXPECT_EQ(CheckError("{\"mass\": 1e400}"),
            "f.json: line 1: number 1e400 is out of range (beyond +-1.8e308)");
  EXPECT_NE(CheckError("[1,\n-2.5E+309]").find("line 2: number -2.5E+309 is out of range"),
            std::string::npos);
  EXPECT_NE(CheckError("[1" + std::string(400, '0') + "]").find("is out of range"),
            std::string::npos);
  // In range, or too small (rounds to 0 as in every JSON parser): accepted.
  for (const char* fine : {"[1.7e308]", "[1e-400]", "[0.000001e-320]", "[0e999999]",
                           "[123456789012345678901234567890]", "[-0.0]", "[\"1e400\"]"}) {
    EXPECT_EQ(CheckError(fine), "") << fine;
  }
}

TEST(JsonLimitsTest, ParseErrorsAreOneLineNamingTheFile) {
  try {
    ParseJsonChecked<nlohmann::json>("{\"a\": [1, 2,", "f.json");
    FAIL() << "no error";
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.rfind("f.json: not valid JSON (parse error at line 1, column ", 0), 0u)
        << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.find("json.exception"), std::string::npos) << message;
  }
  try {
    ParseJsonChecked<nlohmann::ordered_json>("[1e400]", "f.json");
    FAIL() << "no error";
  } catch (const InputError& error) {
    EXPECT_EQ(std::string(error.what()).find("json.exception"), std::string::npos);
  }
  EXPECT_EQ(ParseJsonChecked<nlohmann::json>("{\"a\": [1]}", "f.json")["a"][0], 1);
  // A long parser message is cut.
  EXPECT_LE(DescribeJsonParseError(std::string(5000, 'x').c_str()).size(), 240u);
}

// nlohmann's get<int>() of 1e300 converts a double out of range (undefined behaviour, found by
// the dataset_meta fuzzer): readers ask JsonNumberFits first.
TEST(JsonLimitsTest, IntegerFieldsMustFitTheirType) {
  const auto fits_int = [](const char* text) {
    return JsonNumberFits<int>(nlohmann::json::parse(text));
  };
  EXPECT_TRUE(fits_int("7"));
  EXPECT_TRUE(fits_int("-2147483648"));
  EXPECT_FALSE(fits_int("2147483648"));
  EXPECT_FALSE(fits_int("1e300"));
  EXPECT_FALSE(fits_int("3.0"));
  EXPECT_TRUE(fits_int("\"text\""));  // not a number: get<int> reports the type
  EXPECT_TRUE(JsonNumberFits<uint64_t>(nlohmann::json::parse("18446744073709551615")));
  EXPECT_FALSE(JsonNumberFits<uint64_t>(nlohmann::json::parse("-1")));
  EXPECT_FALSE(JsonNumberFits<uint64_t>(nlohmann::json::parse("1.8446744073709552e19")));
  EXPECT_TRUE(JsonNumberFits<double>(nlohmann::json::parse("1e300")));
}

}  // namespace
}  // namespace gos
