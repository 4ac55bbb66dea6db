// Known answers for lavender::Rng. Its header promises the same numbers on
// every machine and standard library, so the first draws for fixed seeds are
// written out here. They were computed with a separate implementation of
// SplitMix64 and xoshiro256** written from the published algorithms (which
// reproduces their reference outputs: SplitMix64 from 0 gives
// 0xe220a8397b1dcdaf, xoshiro256** from {1, 2, 3, 4} gives 11520, 0,
// 1509978240, ...), not with this one. A change here changes every world.
#include "lavender/common/rng.h"

#include <array>
#include <cstdint>

#include <gtest/gtest.h>

namespace lavender {
namespace {

template <std::size_t N>
std::array<std::uint64_t, N> draws(Rng rng) {
  std::array<std::uint64_t, N> out{};
  for (auto& x : out) x = rng.next_u64();
  return out;
}

TEST(Rng, NextU64KnownAnswers) {
  EXPECT_EQ(draws<4>(Rng(0)), (std::array<std::uint64_t, 4>{0x99ec5f36cb75f2b4ull, 0xbf6e1f784956452aull,
                                                            0x1a5f849d4933e6e0ull, 0x6aa594f1262d2d2cull}));
  EXPECT_EQ(draws<4>(Rng(1)), (std::array<std::uint64_t, 4>{0xb3f2af6d0fc710c5ull, 0x853b559647364ceaull,
                                                            0x92f89756082a4514ull, 0x642e1c7bc266a3a7ull}));
  EXPECT_EQ(draws<4>(Rng(42)), (std::array<std::uint64_t, 4>{0x15780b2e0c2ec716ull, 0x6104d9866d113a7eull,
                                                             0xae17533239e499a1ull, 0xecb8ad4703b360a1ull}));
}

TEST(Rng, UniformKnownAnswers) {
  // (next_u64 >> 11) * 2^-53: exact in double, so compared exactly.
  Rng rng(1);
  EXPECT_EQ(rng.uniform(), 0.7029218331588505);
  EXPECT_EQ(rng.uniform(), 0.5204366199388569);
  EXPECT_EQ(rng.uniform(), 0.5741057000197225);
  EXPECT_EQ(rng.uniform(), 0.39132860204190445);
  Rng ranged(7);
  EXPECT_EQ(ranged.uniform(2, 5), 4.101729446539069);
  EXPECT_EQ(ranged.uniform(2, 5), 2.836253688421353);
  EXPECT_EQ(ranged.uniform(2, 5), 4.51888238562926);
}

TEST(Rng, StreamKnownAnswers) {
  // stream(name) seeds a new generator with SplitMix64 of (seed ^ FNV-1a(name)).
  EXPECT_EQ(draws<4>(Rng(1).stream("x")), (std::array<std::uint64_t, 4>{0x6cf3777a5696e817ull, 0xd2ab3efa63b36b1full,
                                                                        0x5a46bde64d39bc41ull, 0xb0e2ae70dfcc35b1ull}));
  EXPECT_EQ(draws<2>(Rng(1).stream("y")), (std::array<std::uint64_t, 2>{0x0c5a03e00b4db190ull, 0x090bebc1427d8119ull}));
  EXPECT_EQ(draws<2>(Rng(1).stream("")), (std::array<std::uint64_t, 2>{0x8bca2fa9a52045feull, 0x10b1f3c4ebae3b2full}));
  EXPECT_EQ(draws<2>(Rng(1).stream("x").stream("x")),
            (std::array<std::uint64_t, 2>{0xab8ea81a9345d721ull, 0x9125f945e22da722ull}));
}

TEST(Rng, StreamDoesNotDependOnDrawsAlreadyMade) {
  // A stream is named from the seed, not from the state: drawing from the
  // parent first must not move it.
  Rng parent(1);
  for (int i = 0; i < 5; ++i) parent.next_u64();
  EXPECT_EQ(draws<2>(parent.stream("x")), draws<2>(Rng(1).stream("x")));
}

TEST(Rng, UniformIntKnownAnswersAndBounds) {
  // lo + next_u64 % (hi - lo + 1).
  Rng rng(7);
  std::array<int, 8> got{};
  for (int& x : got) x = rng.uniform_int(-3, 3);
  EXPECT_EQ(got, (std::array<int, 8>{-3, 3, -2, -2, 3, 2, -2, -1}));
  // The whole int range: the span (2^32) must not overflow.
  Rng full(9);
  EXPECT_EQ(full.uniform_int(INT32_MIN, INT32_MAX), 1981390944);
  EXPECT_EQ(full.uniform_int(INT32_MIN, INT32_MAX), 1364392953);
  EXPECT_EQ(full.uniform_int(INT32_MIN, INT32_MAX), -1333765353);
  Rng one(3);
  for (int i = 0; i < 10; ++i) EXPECT_EQ(one.uniform_int(4, 4), 4);
}

TEST(Rng, BernoulliIsUniformBelowP) {
  // Seed 5's uniforms: 0.288, 0.602, 0.650, 0.822, 0.517, 0.785, 0.504, 0.809.
  Rng rng(5);
  std::array<bool, 8> got{};
  for (auto&& x : got) x = rng.bernoulli(0.5);
  EXPECT_EQ(got, (std::array<bool, 8>{true, false, false, false, false, false, false, false}));
  Rng never(5), always(5);
  for (int i = 0; i < 100; ++i) {
    EXPECT_FALSE(never.bernoulli(0.0));
    EXPECT_TRUE(always.bernoulli(1.0));
  }
}

TEST(Rng, NormalKnownAnswers) {
  // Box-Muller on (1 - uniform, uniform). std::log, std::sqrt and std::cos
  // are not required to round correctly, so the last bits may differ between
  // C libraries: 1e-12 is far below any use (a plant's position in
  // micrometres) and far above a few ulps of 10.
  Rng rng(3);
  EXPECT_NEAR(rng.normal(10, 2), 8.055786297087668, 1e-12);
  EXPECT_NEAR(rng.normal(10, 2), 8.62830580493318, 1e-12);
  EXPECT_NEAR(rng.normal(10, 2), 8.302687326550107, 1e-12);
  Rng fixed(3);
  EXPECT_EQ(fixed.normal(1.5, 0.0), 1.5);  // zero spread: the mean, whatever the draw
}

TEST(Rng, CopiesReplayTheSameSequence) {
  Rng a(123);
  a.next_u64();
  Rng b = a;
  EXPECT_EQ(draws<3>(a), draws<3>(b));
}

}  // namespace
}  // namespace lavender
