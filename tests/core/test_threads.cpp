// SPDX-License-Identifier: Apache-2.0
// The hand-overs between threads, on real threads (scripts/sanitize.sh tsan runs these under
// ThreadSanitizer): the SPSC ring in order and complete, and the engine on its own thread
// with a GUI-like thread posting commands, reading the arm state and status and requesting
// E-stops while the sample drain records every cycle and forwards a copy.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>

#include <unistd.h>

#include "EngineTestSupport.hpp"
#include "concurrency/SpscRing.hpp"
#include "engine/EngineCommand.hpp"
#include "record/SampleDrain.hpp"

using namespace wb;
using namespace std::chrono_literals;

TEST(SpscRingThreads, EveryItemArrivesOnceAndInOrder) {
  concurrency::SpscRing<std::uint64_t> ring(64);  // small, so both ends meet the full and empty cases
  constexpr std::uint64_t kItems = 200000;
  std::thread producer([&] {
    for (std::uint64_t i = 0; i < kItems;)
      if (ring.tryPush(i)) ++i;
      else std::this_thread::yield();
  });
  std::uint64_t expected = 0, outOfOrder = 0, v = 0;
  while (expected < kItems) {
    if (!ring.tryPop(v)) {
      std::this_thread::yield();
      continue;
    }
    outOfOrder += v != expected;
    expected = v + 1;
  }
  producer.join();
  EXPECT_EQ(outOfOrder, 0u);
  EXPECT_FALSE(ring.tryPop(v)) << "nothing beyond what was pushed";
}

TEST(EngineThreads, CommandsStatusAndTheDrainRunBesideTheCycle) {
  auto m = test::rv2f();
  engine::EngineConfig cfg;
  cfg.realtime = false;
  engine::Engine e(m, std::make_unique<link::SimulatedLink>(*m, 2e-3, test::rv2fStart()), cfg);
  std::string err;
  ASSERT_TRUE(e.open(err)) << err;

  concurrency::SpscRing<engine::CycleSample> gui(1 << 12);
  std::atomic<std::uint64_t> observed{0};
  record::SampleDrain drain(e.samples(), &gui, [&](const engine::CycleSample&) { observed.fetch_add(1); });
  const auto csv = std::filesystem::temp_directory_path() / ("wb-threads-" + std::to_string(::getpid()) + ".csv");
  record::RunInfo info;
  info.robot = "rv2f";
  info.link = "simulated";
  info.controller = "jog";
  info.period = 2e-3;
  info.dof = 6;
  info.model = m;
  ASSERT_TRUE(drain.startRecording(csv.string(), info, err)) << err;
  drain.start();
  e.start();

  std::atomic<bool> done{false};
  std::uint64_t guiSamples = 0;
  std::thread reader([&] {  // the GUI's plot timer
    engine::CycleSample s;
    while (!done.load())
      while (gui.tryPop(s)) ++guiSamples;
  });
  // The GUI thread: jog, read state and status, E-stop, reset, for about 0.6 s.
  engine::ArmState arm;
  engine::EngineStatus st;
  int reads = 0;
  for (int k = 0; k < 300; ++k) {
    if (k % 50 == 0) (void)e.post(engine::EngineCommand::jogJoint(k / 50 % 6, 0.2));
    if (k % 100 == 70) e.requestEStop();
    if (k % 100 == 90) (void)e.post(engine::EngineCommand::simple(engine::EngineCommand::Type::ResetStop));
    reads += e.armState().read(arm);
    reads += e.status().read(st);
    e.heartbeat();
    std::this_thread::sleep_for(2ms);
  }
  e.stop();
  drain.stop();
  done = true;
  reader.join();

  const auto s = e.summary();
  EXPECT_GT(s.cycles, 50u);
  EXPECT_EQ(s.samplesDropped, 0u);
  EXPECT_EQ(observed.load(), s.cycles) << "the drain saw every cycle";
  EXPECT_GT(reads, 0);
  EXPECT_GT(guiSamples + drain.forwardDropped(), 0u);
  EXPECT_LE(guiSamples + drain.forwardDropped(), s.cycles);
  std::ifstream f(csv);
  std::uint64_t lines = 0;
  for (std::string line; std::getline(f, line);) ++lines;
  EXPECT_EQ(lines, s.cycles + 1) << "a header and one row per cycle";
  std::filesystem::remove(csv);
  std::filesystem::remove(csv.string() + ".json");
}
