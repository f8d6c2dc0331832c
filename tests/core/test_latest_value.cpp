// SPDX-License-Identifier: Apache-2.0
#include <gtest/gtest.h>

#include <thread>

#include "engine/ArmState.hpp"
#include "concurrency/LatestValue.hpp"

using wb::concurrency::LatestValue;
using wb::engine::ArmState;

TEST(LatestValue, ReaderSeesOnlyFreshValues) {
  LatestValue<int> b;
  int v = -1;
  EXPECT_FALSE(b.read(v));
  b.publish(1);
  b.publish(2);
  ASSERT_TRUE(b.read(v));
  EXPECT_EQ(v, 2);  // the freshest; 1 was skipped
  EXPECT_FALSE(b.read(v));
  EXPECT_EQ(v, 2);
  b.publish(3);
  ASSERT_TRUE(b.read(v));
  EXPECT_EQ(v, 3);
}

TEST(LatestValue, ConcurrentReaderNeverSeesATornOrOlderValue) {
  LatestValue<ArmState> b;
  constexpr std::uint64_t kCount = 200000;
  std::thread writer([&] {
    ArmState s;
    s.dof = 6;
    for (std::uint64_t k = 1; k <= kCount; ++k) {
      s.sequence = k;
      for (int i = 0; i < 6; ++i) s.q[i] = static_cast<double>(k) + i;  // every field tied to k
      b.publish(s);
    }
  });
  std::uint64_t last = 0, reads = 0;
  bool torn = false, backwards = false;
  ArmState s;
  while (last < kCount) {
    if (!b.read(s)) continue;
    ++reads;
    backwards |= s.sequence <= last;
    for (int i = 0; i < 6; ++i) torn |= s.q[i] != static_cast<double>(s.sequence) + i;
    last = s.sequence;
  }
  writer.join();
  EXPECT_FALSE(torn);
  EXPECT_FALSE(backwards);
  EXPECT_GT(reads, 0u);
  EXPECT_EQ(last, kCount);
}
