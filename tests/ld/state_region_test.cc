// state_region_test.cc: the controller state region at run time (this binary is linked with
// ld/fw_state.ld): bounds and component parts from the linker symbols contain the slots, and
// prefault + lock of exactly that region leaves every page resident.
#include "firmware/app/state_region.h"

#include <errno.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cstdint>
#include <vector>

#include "firmware/app/static_state.h"
#include "gtest/gtest.h"

namespace {

struct Workspace {
  double kkt[20000];  // 160 kB: several pages
};
struct Small {
  int value = 7;
};

FW_STATE_SECTION("qp") fw::app::StaticSlot<Workspace> g_qp_slot;
FW_STATE_SECTION("controller") fw::app::StaticSlot<Small> g_controller_slot;
FW_STATE_SECTION("planner") unsigned char g_plan[5000];

bool Inside(const void* p, std::size_t n, const fw::app::StateRegion& r) {
  const auto* b = static_cast<const unsigned char*>(p);
  return b >= r.begin && b + n <= r.end;
}

TEST(StateRegion, BoundsAndPartsContainTheSlots) {
  const fw::app::StateRegion r = fw::app::ControllerStateRegion();
  ASSERT_TRUE(r.present());
  EXPECT_TRUE(Inside(&g_qp_slot, sizeof(g_qp_slot), r));
  EXPECT_TRUE(Inside(&g_controller_slot, sizeof(g_controller_slot), r));
  EXPECT_TRUE(Inside(g_plan, sizeof(g_plan), r));
  const std::uintptr_t page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(r.begin) % page, 0u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(r.end) % page, 0u);
  EXPECT_GE(r.parts[0].bytes, sizeof(g_controller_slot));  // controller
  EXPECT_GE(r.parts[1].bytes, sizeof(g_qp_slot));          // qp
  EXPECT_GE(r.parts[2].bytes, sizeof(g_plan));             // planner
  EXPECT_EQ(r.parts[3].bytes, 0u);                         // buffers: none in this binary
  std::size_t sum = 0;
  for (const fw::app::StatePart& p : r.parts) sum += p.bytes;
  EXPECT_EQ(sum, r.used_bytes);  // parts are contiguous from the start
  EXPECT_LE(r.used_bytes, r.bytes());
  EXPECT_LT(r.bytes() - r.used_bytes, static_cast<std::size_t>(64 * 1024));  // padding < MAXPAGESIZE
}

TEST(StateRegion, PrefaultAndLockMakesEveryPageResident) {
  Small& s = g_controller_slot.Construct();
  EXPECT_EQ(s.value, 7);
  const fw::app::RtStepResult step = fw::app::PrefaultAndLockState(true);
  EXPECT_STREQ(step.step, "lock_state");
  ASSERT_TRUE(step.attempted);
  // Locking needs CAP_IPC_LOCK or RLIMIT_MEMLOCK; without it the failure is reported.
  if (!step.ok) {
    EXPECT_TRUE(step.err == EPERM || step.err == ENOMEM || step.err == EAGAIN) << step.detail.data();
  }
  const fw::app::StateRegion r = fw::app::ControllerStateRegion();
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> resident((r.bytes() + page - 1) / page);
  ASSERT_EQ(mincore(r.begin, r.bytes(), resident.data()), 0) << errno;
  std::size_t n = 0;
  for (unsigned char v : resident) n += (v & 1u);
  EXPECT_EQ(n, resident.size()) << "pages resident after the prefault";
  EXPECT_EQ(s.value, 7);  // the prefault keeps every byte
  if (step.ok) munlock(r.begin, r.bytes());
}

}  // namespace
