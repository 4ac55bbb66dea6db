// The configuration machinery: defaults, rules, unknown keys, --set overrides,
// and the messages a user reads.
#include <optional>

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include "lavender/common/error.h"
#include "lavender/config/visit.h"
#include "lavender/control/params.h"

namespace lavender::config {
namespace {

using ::testing::HasSubstr;

struct Inner {
  double gain = 1.0;
  std::vector<double> range{0, 1};
  template <class V>
  void visit(V& v) {
    v("gain", gain, positive());
    v("range", range, size_is(2));
  }
  void validate(const Checker& c) const {
    if (range[0] > range[1]) c.fail("range", "must be [min, max] with min <= max", range);
  }
};

struct Keyframe {
  double time_s = 0;
  std::string sky = "clear";
  template <class V>
  void visit(V& v) {
    v("time_s", time_s, non_negative());
    v("sky", sky, one_of({"clear", "cloudy"}));
  }
};

struct Outer {
  int count = 3;
  bool enabled = false;
  std::string name = "x";
  std::uint64_t seed = 7;
  Inner inner;
  std::vector<Keyframe> schedule;
  template <class V>
  void visit(V& v) {
    v("count", count, int_at_least(1));
    v("enabled", enabled);
    v("name", name);
    v("seed", seed);
    v("inner", inner);
    v("schedule", schedule);
  }
};

std::string error_of(const std::string& yaml, const std::vector<std::string>& sets = {}) {
  Document doc = from_string(yaml, "w.yaml");
  try {
    apply_overrides(doc, sets);
    read_document<Outer>(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsFillWhatIsAbsent) {
  const Outer o = read_document<Outer>(from_string("count: 5\ninner: {gain: 2.5}\n", "w.yaml"));
  EXPECT_EQ(o.count, 5);
  EXPECT_EQ(o.inner.gain, 2.5);
  EXPECT_EQ(o.inner.range, (std::vector<double>{0, 1}));
  EXPECT_EQ(o.seed, 7u);
  EXPECT_FALSE(o.enabled);
}

TEST(Config, ListsOfStructs) {
  const Outer o = read_document<Outer>(
      from_string("schedule:\n  - {time_s: 0}\n  - {time_s: 5, sky: cloudy}\n", "w.yaml"));
  ASSERT_EQ(o.schedule.size(), 2u);
  EXPECT_EQ(o.schedule[1].sky, "cloudy");
  EXPECT_EQ(error_of("schedule:\n  - {time_s: -1}\n"), "w.yaml: schedule[0].time_s: must be >= 0, got -1");
  EXPECT_THAT(error_of("schedule:\n  - {time_s: 1, colour: red}\n"),
              HasSubstr("w.yaml: schedule[0].colour: unknown key"));
}

TEST(Config, RuleMessagesNameFileKeyRuleAndValue) {
  EXPECT_EQ(error_of("count: 0\n"), "w.yaml: count: must be an integer >= 1, got 0");
  EXPECT_EQ(error_of("inner:\n  gain: -0.8\n"), "w.yaml: inner.gain: must be > 0, got -0.8");
  EXPECT_EQ(error_of("inner: {range: [1, 0]}\n"),
            "w.yaml: inner.range: must be [min, max] with min <= max, got [1, 0]");
  EXPECT_EQ(error_of("inner: {range: [1, 2, 3]}\n"), "w.yaml: inner.range: must be a list of 2 numbers, got a list");
}

TEST(Config, TypeMessages) {
  EXPECT_EQ(error_of("count: 2.5\n"), "w.yaml: count: must be an integer, got 2.5");
  EXPECT_EQ(error_of("count: many\n"), "w.yaml: count: must be an integer, got many");
  EXPECT_EQ(error_of("enabled: perhaps\n"), "w.yaml: enabled: must be true or false, got perhaps");
  EXPECT_EQ(error_of("inner: 3\n"), "w.yaml: inner: must be a map, got 3");
  EXPECT_EQ(error_of("inner: {gain: .nan}\n"), "w.yaml: inner.gain: must be a finite number, got .nan");
  EXPECT_EQ(error_of("seed: -1\n"), "w.yaml: seed: must be a non-negative integer, got -1");
  EXPECT_EQ(error_of("schedule: 4\n"), "w.yaml: schedule: must be a list, got 4");
}

struct WithBlock {
  int count = 1;
  std::optional<Inner> block;  // absent: empty, and left out of the JSON
  template <class V>
  void visit(V& v) {
    v("count", count);
    v("block", block);
  }
};

TEST(Config, AnOptionalBlockIsThereOnlyWhenWritten) {
  const auto absent = read_document<WithBlock>(from_string("count: 2\n", "w.yaml"));
  EXPECT_FALSE(absent.block.has_value());
  EXPECT_FALSE(to_json(absent).contains("block"));
  const auto empty = read_document<WithBlock>(from_string("block: {}\n", "w.yaml"));
  ASSERT_TRUE(empty.block.has_value());
  EXPECT_EQ(empty.block->gain, 1.0);  // the defaults
  EXPECT_EQ(to_json(empty)["block"]["gain"], 1.0);
  const auto given = read_document<WithBlock>(from_string("block: {gain: 3}\n", "w.yaml"));
  EXPECT_EQ(given.block->gain, 3.0);
  // Its rules, validation and unknown keys hold as for any block.
  const auto error = [](const std::string& yaml) {
    try {
      read_document<WithBlock>(from_string(yaml, "w.yaml"));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("block: {gain: -1}\n"), "w.yaml: block.gain: must be > 0, got -1");
  EXPECT_EQ(error("block: {range: [2, 1]}\n"), "w.yaml: block.range: must be [min, max] with min <= max, got [2, 1]");
  EXPECT_THAT(error("block: {gian: 1}\n"), HasSubstr("w.yaml: block.gian: unknown key"));
  EXPECT_EQ(error("block: 3\n"), "w.yaml: block: must be a map, got 3");
}

TEST(Config, UnknownKeysAreErrors) {
  EXPECT_THAT(error_of("cuont: 3\n"), HasSubstr("w.yaml: cuont: unknown key (known here: "));
  EXPECT_THAT(error_of("cuont: 3\n"), HasSubstr("count"));
  EXPECT_THAT(error_of("inner: {gain: 1, gian: 2}\n"), HasSubstr("w.yaml: inner.gian: unknown key (known here: gain, range)"));
}

// YAML allows a map or a list as a key (found by tests/fuzz/).
TEST(Config, KeysThatAreNotNamesAreErrors) {
  EXPECT_EQ(error_of("inner:\n  ? [gain]\n  : 1\n"), "w.yaml: inner: keys must be names, got a list");
  EXPECT_EQ(error_of("? {count: 1}\n: 2\n"), "w.yaml: the top level: keys must be names, got a map");
}

TEST(Config, OverridesAreValidatedTheSameWayAndNamed) {
  Document doc = from_string("count: 2\n", "w.yaml");
  apply_overrides(doc, {"count=9", "inner.gain=0.5", "inner.range=[2, 3]"});
  const Outer o = read_document<Outer>(doc);
  EXPECT_EQ(o.count, 9);
  EXPECT_EQ(o.inner.gain, 0.5);
  EXPECT_EQ(o.inner.range, (std::vector<double>{2, 3}));
  EXPECT_EQ(error_of("{}", {"inner.gain=-1"}), "--set: inner.gain: must be > 0, got -1");
  EXPECT_THAT(error_of("{}", {"inner.gian=1"}), HasSubstr("--set: inner.gian: unknown key"));
  EXPECT_EQ(error_of("{}", {"=3"}), "--set =3: must have the form key.path=value");
  EXPECT_EQ(error_of("{}", {"count"}), "--set count: must have the form key.path=value");
  EXPECT_EQ(error_of("count: 3\n", {"count.x=1"}), "--set count.x: count is not a map of keys");
}

TEST(Config, WritesTheConfigurationAsUsed) {
  Outer o;
  o.schedule.push_back({2.0, "cloudy"});
  const nlohmann::json j = to_json(o);
  EXPECT_EQ(j["count"], 3);
  EXPECT_EQ(j["inner"]["gain"], 1.0);
  EXPECT_EQ(j["schedule"][0]["sky"], "cloudy");
  // What is written reads back to the same values.
  const Outer back = read_document<Outer>(from_string(j.dump(), "json"));
  EXPECT_EQ(to_json(back), j);
}

TEST(Config, MissingFileAndBadYaml) {
  EXPECT_THAT([] { load_file("/nonexistent/w.yaml", "world file"); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq("/nonexistent/w.yaml: no such file")));
  EXPECT_THAT([] { load_file("/tmp", "world file"); },
              ::testing::ThrowsMessage<InputError>(::testing::StrEq("/tmp: is a folder, not a world file")));
  EXPECT_THROW(from_string("a: [1, 2\n", "bad.yaml"), InputError);
  EXPECT_THROW(from_string("- 1\n- 2\n", "list.yaml"), InputError);
}

TEST(Config, AnEmptyDocumentIsAnErrorNotAllDefaults) {
  const auto message = [](const std::string& yaml) {
    try {
      from_string(yaml, "s.yaml");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  for (const char* empty : {"", "\n  \n", "# a comment\n# another\n", "---\n# c\n...\n"}) {
    EXPECT_EQ(message(empty), "s.yaml: the file is empty") << "[" << empty << "]";
  }
  EXPECT_EQ(message("~\n"), "s.yaml: the top level must be a map of keys");
  EXPECT_EQ(message("just words\n"), "s.yaml: the top level must be a map of keys");
  EXPECT_EQ(message("{}\n"), "");  // all defaults, said on purpose
  EXPECT_EQ(message("# header\na: 1\n"), "");
}

TEST(Config, ControllerKeys) {
  Document doc = from_string("controller: {window: 5, depth_threshold_m: 2.5}\n", "c.yaml");
  control::ControllerParams p;
  Reader r(doc);
  r.read_at("controller", p);
  r.finish();
  EXPECT_EQ(p.window, 5);
  EXPECT_EQ(p.depth_threshold_m, 2.5);
  EXPECT_EQ(p.column_background_ratio, 0.97);
}

}  // namespace
}  // namespace lavender::config
