#include "cli/json_writer.h"

#include <gtest/gtest.h>

#include <cmath>

namespace bdx {
namespace {

TEST(JsonObject, EscapesStringsAndWritesNonFiniteAsNull) {
  JsonObject o;
  o.Add("file", "a\"b\\c\n")
      .Add("n", int64_t{3})
      .Add("x", 0.25)
      .Add("bad", std::nan(""))
      .Add("ok", true)
      .AddRaw("v", "{\"a\":1}");
  EXPECT_EQ(o.str(),
            "{\"file\":\"a\\\"b\\\\c\\n\",\"n\":3,\"x\":0.25,\"bad\":null,\"ok\":true,"
            "\"v\":{\"a\":1}}");
}

TEST(JsonNumber, RoundTripsNineSignificantDigits) {
  EXPECT_EQ(JsonNumber(0.1778), "0.1778");
  EXPECT_EQ(JsonNumber(1e-12), "1e-12");
  EXPECT_DOUBLE_EQ(std::stod(JsonNumber(1.0 / 3)), 0.333333333);
}

TEST(JsonArray, JoinsNumbersStringsAndRawValuesWithCommas) {
  EXPECT_EQ(JsonArray().str(), "[]");
  JsonArray a;
  a.Add(3).Add(0.25).Add(std::nan("")).AddString("a\"b").AddRaw("{\"k\":1}");
  EXPECT_EQ(a.str(), "[3,0.25,null,\"a\\\"b\",{\"k\":1}]");
}

}  // namespace
}  // namespace bdx
