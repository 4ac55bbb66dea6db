// Shards: K/N parsing and ownership (disjoint, complete, balanced), the
// fingerprint's known answers, and shard.json read back as written or
// refused with the key that is wrong.
#include "lavender/campaign/shard.h"

#include <fstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "cli.h"
#include "lavender/common/error.h"

namespace lavender::campaign {
namespace {

using ::testing::HasSubstr;
using ::testing::ThrowsMessage;

TEST(Shard, ParsesKOfNAndRefusesTheRest) {
  const ShardSpec s = parse_shard("2/5");
  EXPECT_EQ(s.k, 2);
  EXPECT_EQ(s.n, 5);
  for (const char* bad : {"0/3", "4/3", "3", "/3", "3/", "a/b", "1/0", "-1/2", "1/2/3", " 1/2", "1/100001"}) {
    EXPECT_THAT([&] { parse_shard(bad); }, ThrowsMessage<InputError>(HasSubstr("--shard: must be K/N"))) << bad;
  }
}

TEST(Shard, TheShardsAreDisjointCompleteAndBalanced) {
  for (int n : {1, 2, 3, 4, 7}) {
    std::vector<int> owners(23, 0), sizes(n, 0);
    for (int k = 1; k <= n; ++k) {
      for (std::size_t i = 0; i < owners.size(); ++i) {
        if (ShardSpec{k, n}.owns(i)) ++owners[i], ++sizes[k - 1];
      }
    }
    for (int o : owners) EXPECT_EQ(o, 1) << "n = " << n;
    const auto [least, most] = std::minmax_element(sizes.begin(), sizes.end());
    EXPECT_LE(*most - *least, 1) << "n = " << n;
  }
}

TEST(Shard, FingerprintKnownAnswers) {
  // FNV-1a, 64 bits: the offset basis for "", and the published value for "a".
  EXPECT_EQ(fingerprint(""), "cbf29ce484222325");
  EXPECT_EQ(fingerprint("a"), "af63dc4c8601ec8c");
  EXPECT_NE(fingerprint("{\"a\":1}"), fingerprint("{\"a\":2}"));
}

ShardManifest example() {
  ShardManifest m;
  m.outline.name = "sweep";
  m.outline.config_given = {{"name", "sweep"}};
  m.outline.config_used = {{"name", "sweep"}, {"runs", {{"count", 2}}}};
  m.outline.sweep_keys = {"controller.v_max"};
  m.outline.variants = {{"variant_000", {{"controller.v_max", "0.3"}}, {{"run_00_seed_1", 1}, {"run_01_seed_2", 2}}},
                        {"variant_001", {{"controller.v_max", "0.5"}}, {{"run_00_seed_1", 1}, {"run_01_seed_2", 2}}}};
  m.plan_hash = "0123456789abcdef";
  m.software = {{"name", "lavender"}, {"version", "1"}, {"commit", "abc"}};
  m.shard = {2, 3};
  m.scenario = "/data/sweep.yaml";
  m.sets = {"monitors.time_limit_s=5"};
  return m;
}

TEST(Shard, ShardJsonReadsBackAsWritten) {
  testing::ScratchDir dir("shard_json");
  const ShardManifest m = example();
  std::ofstream(dir / "shard.json") << shard_json(m).dump(2);
  const ShardManifest back = read_shard_json(dir / "shard.json");
  EXPECT_EQ(shard_json(back), shard_json(m));
  EXPECT_EQ(back.outline.run_count(), 4u);
  EXPECT_EQ(back.outline.run_dir("/r", 1, 0), std::filesystem::path("/r/variant_001/run_00_seed_1"));
  EXPECT_EQ(back.outline.title(1), "sweep controller.v_max=0.5");
  EXPECT_EQ(shard_command(back, {3, 3}, "/r/shards/3"),
            "lavender run /data/sweep.yaml --shard 3/3 --resume --out /r/shards/3 --set monitors.time_limit_s=5");
}

TEST(Shard, AShardJsonThatIsWrongNamesTheKey) {
  testing::ScratchDir dir("shard_json_bad");
  const auto refused = [&](nlohmann::json j, const std::string& message) {
    std::ofstream(dir / "shard.json", std::ios::trunc) << j.dump();
    EXPECT_THAT([&] { read_shard_json(dir / "shard.json"); }, ThrowsMessage<InputError>(HasSubstr(message))) << j.dump();
  };
  nlohmann::json j = shard_json(example());
  refused(nlohmann::json::array(), "shard.json: plan: missing");
  auto escaping = j;
  escaping["plan"]["variants"][0]["runs"][1]["id"] = "../../etc";
  refused(escaping, "plan.variants[0].runs[1].id: must be a plain folder name");
  auto seed = j;
  seed["plan"]["variants"][1]["runs"][0]["seed"] = -4;
  refused(seed, "plan.variants[1].runs[0].seed: must be a non-negative integer");
  auto split = j;
  split["shard"] = {{"k", 4}, {"n", 3}};
  refused(split, "shard: must be K/N");
  std::ofstream(dir / "shard.json", std::ios::trunc) << "{ not json";
  EXPECT_THAT([&] { read_shard_json(dir / "shard.json"); }, ThrowsMessage<InputError>(HasSubstr("not valid JSON")));
  // A number beyond a double (found by tests/fuzz/): nlohmann's out_of_range, not a parse_error.
  std::ofstream(dir / "shard.json", std::ios::trunc) << "{\"plan_hash\": 555555555555e555755555554}";
  EXPECT_THAT([&] { read_shard_json(dir / "shard.json"); }, ThrowsMessage<InputError>(HasSubstr("not valid JSON")));
}

}  // namespace
}  // namespace lavender::campaign
