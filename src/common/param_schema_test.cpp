#include "common/param_schema.hpp"

#include <gtest/gtest.h>

namespace botlab {
namespace {

struct Knobs {
  double gain = 1.5;
  int count = 3;
  bool on = false;
  std::string mode = "fast";
};

ParamSchema knobs_schema(Knobs* k) {
  ParamSchema s;
  s.add("gain", &k->gain, "a gain", positive())
      .add("count", &k->count, "a count", between(1, 10))
      .add("on", &k->on, "a switch")
      .add("mode", &k->mode, "a mode", {"fast", "slow"});
  return s;
}

TEST(ParamSchema, SetsFieldsByNameFromText) {
  Knobs k;
  ParamSchema s = knobs_schema(&k);
  EXPECT_EQ(s.set("gain", "2.25"), "");
  EXPECT_EQ(s.set("count", "7"), "");
  EXPECT_EQ(s.set("on", "true"), "");
  EXPECT_EQ(s.set("mode", "slow"), "");
  EXPECT_DOUBLE_EQ(k.gain, 2.25);
  EXPECT_EQ(k.count, 7);
  EXPECT_TRUE(k.on);
  EXPECT_EQ(k.mode, "slow");
}

TEST(ParamSchema, ErrorsNameTheKeyAndLeaveTheFieldAlone) {
  Knobs k;
  ParamSchema s = knobs_schema(&k);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {"gain", "0"},      {"gain", "-1"},   {"gain", "abc"},  {"gain", "1.5x"}, {"gain", "nan"},
      {"gain", "inf"},    {"count", "0"},   {"count", "11"},  {"count", "2.5"}, {"count", "99999999999"},
      {"on", "yes-ish"},  {"mode", "warp"}, {"gian", "1.0"}};
  for (const auto& [key, text] : bad) {
    const std::string err = s.set(key, text);
    EXPECT_NE(err.find("'" + key + "'"), std::string::npos) << key << " = " << text << ": " << err;
  }
  EXPECT_DOUBLE_EQ(k.gain, 1.5);
  EXPECT_EQ(k.count, 3);
  EXPECT_FALSE(k.on);
  EXPECT_EQ(k.mode, "fast");
  EXPECT_NE(s.set("gian", "1").find("unknown key"), std::string::npos);
}

enum class Gear { kLow, kHigh };

TEST(ParamSchema, AnEnumerationIsSetAndWrittenByTheNamesOfItsValues) {
  Gear gear = Gear::kLow;
  ParamSchema s;
  s.add_named("gear", &gear, "a gear", {{"low", Gear::kLow}, {"high", Gear::kHigh}});
  EXPECT_EQ(ParamSchema::value_text(*s.find("gear")), "low");
  EXPECT_EQ(ParamSchema::type_name(*s.find("gear")), "one of: low, high");
  EXPECT_EQ(s.set("gear", "high"), "");
  EXPECT_EQ(gear, Gear::kHigh);
  EXPECT_EQ(ParamSchema::value_text(*s.find("gear")), "high");
  const std::string err = s.set("gear", "reverse");
  EXPECT_NE(err.find("'gear'"), std::string::npos) << err;
  EXPECT_NE(err.find("low, high"), std::string::npos) << err;
  EXPECT_EQ(gear, Gear::kHigh);
}

TEST(ParamSchema, ValueTextRoundTripsEveryDouble) {
  double v = 0.0;
  ParamSchema s;
  s.add("v", &v, "a value");
  for (double x : {0.1, 1.0 / 3.0, 2.5e-7, 123456.789, -0.0349, 0.873}) {
    v = x;
    const std::string text = ParamSchema::value_text(*s.find("v"));
    v = 0.0;
    ASSERT_EQ(s.set("v", text), "");
    EXPECT_EQ(v, x) << text;
  }
}

TEST(ParamSchema, NestedSchemasTakeAPrefixAndKeysAreUnique) {
  Knobs a, b;
  ParamSchema s;
  s.add_all("left", knobs_schema(&a)).add_all("right", knobs_schema(&b));
  EXPECT_EQ(s.set("right.count", "9"), "");
  EXPECT_EQ(b.count, 9);
  EXPECT_EQ(a.count, 3);
  EXPECT_THROW(s.add_all("left", knobs_schema(&b)), std::logic_error);
}

TEST(ParamSchema, CheckReportsValuesAProgramSetOutOfRange) {
  Knobs k;
  ParamSchema s = knobs_schema(&k);
  EXPECT_EQ(s.check(), "");
  k.count = 42;
  EXPECT_NE(s.check().find("'count'"), std::string::npos);
}

}  // namespace
}  // namespace botlab
