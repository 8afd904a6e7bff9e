// plan_handoff_test.cc: the deterministic planner hand-off: a plan requested at tick k is used
// from tick k + L exactly; a late solve is a counted miss that keeps the previous plan; a failed
// solve keeps it too; synchronous and worker-thread runs give the same plans.
#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <thread>

#include "firmware/walking/plan_handoff.h"
#include "tests/support/alloc_counter.h"

namespace fw::walking {
namespace {

using Handoff = PlanHandoff<planner::LipmPlanner>;

planner::PlanRequest Walk(double t0, double x_shift = 0.0) {
  planner::PlanRequest r;
  r.t0_s = t0;
  r.horizon_s = 2.0;
  r.double_support_s = 0.1;
  for (int i = 0; i < 4; ++i) {
    planner::Footstep f;
    f.side = i % 2 == 0 ? planner::FootSide::kLeft : planner::FootSide::kRight;
    f.pos_m = Vec3(x_shift + 0.3 * i, i % 2 == 0 ? 0.1 : -0.1, 0.0);
    f.touchdown_s = t0 + 0.6 * i;
    (void)r.footsteps.PushBack(f);
  }
  return r;
}

TEST(PlanHandoff, APlanRequestedAtTickKIsUsedFromTickKPlusL) {
  auto h = std::make_unique<Handoff>();
  ASSERT_EQ(h->Configure(HandoffConfig{5, true}), Status::kOk);
  EXPECT_EQ(h->Update(0), nullptr);
  ASSERT_EQ(h->Request(10, Walk(0.0), Vec4(0, 0.1, 0, 0)), Status::kOk);
  EXPECT_EQ(h->Request(11, Walk(0.0), Vec4::Zero()), Status::kWouldBlock) << "one in flight";
  for (std::uint64_t k = 10; k < 15; ++k) EXPECT_EQ(h->Update(k), nullptr) << k;
  const auto* p = h->Update(15);
  ASSERT_NE(p, nullptr);
  EXPECT_TRUE(p->valid);
  EXPECT_EQ(h->stats().published, 1u);
  EXPECT_EQ(h->stats().rejected_busy, 1u);
  // A second plan replaces the first at its due tick only; the first stays until then.
  ASSERT_EQ(h->Request(20, Walk(0.5, 0.3), Vec4(0.3, 0.1, 0, 0)), Status::kOk);
  for (std::uint64_t k = 20; k < 25; ++k) EXPECT_EQ(h->Update(k)->t0_s, 0.0);
  EXPECT_EQ(h->Update(25)->t0_s, 0.5);
  EXPECT_EQ(h->stats().missed, 0u);
}

TEST(PlanHandoff, AMissedDeadlineKeepsThePreviousPlanAndDropsTheLateOne) {
  auto h = std::make_unique<Handoff>();
  ASSERT_EQ(h->Configure(HandoffConfig{3, false}), Status::kOk);  // worker mode, no worker yet
  ASSERT_EQ(h->Request(0, Walk(0.0), Vec4(0, 0.1, 0, 0)), Status::kOk);
  EXPECT_TRUE(h->WorkPending());
  h->RunPending();  // in time
  EXPECT_EQ(h->Update(2), nullptr);
  ASSERT_NE(h->Update(3), nullptr);
  ASSERT_EQ(h->Request(10, Walk(1.0), Vec4(0, 0.1, 0, 0)), Status::kOk);
  EXPECT_EQ(h->Update(13)->t0_s, 0.0) << "not solved by its deadline: previous plan";
  EXPECT_EQ(h->stats().missed, 1u);
  EXPECT_FALSE(h->in_flight()) << "an unstarted request is dropped";
  h->RunPending();  // nothing to do any more
  EXPECT_EQ(h->Update(14)->t0_s, 0.0);
  EXPECT_EQ(h->stats().published, 1u);
}

TEST(PlanHandoff, AFailedSolveKeepsThePreviousPlan) {
  auto h = std::make_unique<Handoff>();
  ASSERT_EQ(h->Configure(HandoffConfig{1, true}), Status::kOk);
  ASSERT_EQ(h->Request(0, Walk(0.0), Vec4(0, 0.1, 0, 0)), Status::kOk);
  ASSERT_NE(h->Update(1), nullptr);
  planner::PlanRequest bad = Walk(2.0);
  bad.horizon_s = -1.0;
  ASSERT_EQ(h->Request(5, bad, Vec4::Zero()), Status::kOk);
  EXPECT_EQ(h->Update(6)->t0_s, 0.0);
  EXPECT_EQ(h->stats().failed, 1u);
  EXPECT_EQ(h->stats().last_solve_status, Status::kInvalidInput);
}

TEST(PlanHandoff, AWorkerThreadGivesTheSynchronousPlansBitForBit) {
  auto sync = std::make_unique<Handoff>();
  auto threaded = std::make_unique<Handoff>();
  ASSERT_EQ(sync->Configure(HandoffConfig{200, true}), Status::kOk);
  ASSERT_EQ(threaded->Configure(HandoffConfig{200, false}), Status::kOk);
  std::atomic<bool> stop{false};
  std::thread worker([&] {
    while (!stop.load()) {
      if (threaded->WorkPending()) threaded->RunPending();
      std::this_thread::yield();
    }
  });
  std::uint64_t same = 0;
  for (std::uint64_t k = 0; k < 2000; ++k) {
    if (k % 400 == 0) {
      const planner::PlanRequest r = Walk(0.001 * static_cast<double>(k), 0.1 * static_cast<double>(k / 400));
      ASSERT_EQ(sync->Request(k, r, Vec4(0, 0.1, 0, 0)), Status::kOk);
      ASSERT_EQ(threaded->Request(k, r, Vec4(0, 0.1, 0, 0)), Status::kOk);
    }
    // The tick waits a little before each due tick so the test cannot miss a deadline on a
    // loaded machine (the deadline logic itself is tested above).
    if (k % 400 == 199) {
      for (int i = 0; i < 100000000 && !threaded->result_ready(); ++i) std::this_thread::yield();
    }
    const auto* a = sync->Update(k);
    const auto* b = threaded->Update(k);
    ASSERT_EQ(a == nullptr, b == nullptr) << k;
    if (a != nullptr) {
      ASSERT_EQ(a->t0_s, b->t0_s);
      for (int i = 0; i <= a->n_knots; ++i) ASSERT_EQ(a->x[i], b->x[i]);
      ++same;
    }
  }
  stop.store(true);
  worker.join();
  EXPECT_EQ(threaded->stats().missed, 0u);
  EXPECT_EQ(threaded->stats().published, 5u);
  EXPECT_GT(same, 1000u);
}

TEST(PlanHandoff, RequestsAndUpdatesDoNotAllocate) {
  auto h = std::make_unique<Handoff>();
  ASSERT_EQ(h->Configure(HandoffConfig{2, true}), Status::kOk);
  const planner::PlanRequest r = Walk(0.0);
  const std::int64_t before = test_support::TotalAllocations();
  for (std::uint64_t k = 0; k < 50; ++k) {
    if (k % 10 == 0) (void)h->Request(k, r, Vec4(0, 0.1, 0, 0));
    (void)h->Update(k);
  }
  EXPECT_EQ(test_support::TotalAllocations() - before, 0);
}

}  // namespace
}  // namespace fw::walking
