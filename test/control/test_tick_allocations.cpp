// The controller's tick allocates nothing: 1000 ticks of Supervisor::tick balancing in double
// support, and 1000 while following a plan across a contact switch (the left sole released),
// each counted with the C allocator replaced in this test binary (operator new and Eigen both
// allocate through malloc). Its own binary, so that the replacement touches no other test.
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <set>

#include "closed_loop_fixture.hpp"
#include "mc/control/supervisor.hpp"

extern "C" {
void* __libc_malloc(size_t);
void* __libc_calloc(size_t, size_t);
void* __libc_realloc(void*, size_t);
void* __libc_memalign(size_t, size_t);
}

namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(size_t n, size_t size) {
  count();
  return __libc_calloc(n, size);
}
void* realloc(void* p, size_t n) {
  count();
  return __libc_realloc(p, n);
}
void* aligned_alloc(size_t alignment, size_t n) {
  count();
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, size_t alignment, size_t n) {
  count();
  *out = __libc_memalign(alignment, n);
  return *out ? 0 : ENOMEM;
}
}

namespace mc {
namespace {

struct Loop {
  testing::ClosedLoop loop{"stairs_paper"};
  Supervisor supervisor{loop.model, SupervisorConfig{}};

  // One tick: the supervisor's work counted, the simulation's not. Returns the allocations.
  long tick(const ControlTick** out = nullptr) {
    const SimState s = loop.sim.state();
    allocations = 0;
    counting = true;
    const ControlTick& t = supervisor.tick(s.time, s.config, s.nu);
    counting = false;
    const long n = allocations;
    if (out) *out = &t;
    loop.sim.set_joint_torques(t.tau);
    loop.sim.step();
    return n;
  }
};

TEST(TickAllocations, CountingSeesAllocations) {  // the counter itself works
  allocations = 0;
  counting = true;
  Eigen::VectorXd* v = new Eigen::VectorXd(100);  // operator new and Eigen's malloc
  counting = false;
  delete v;
  EXPECT_EQ(allocations, 2);
}

TEST(TickAllocations, DoubleSupportBalancingAllocatesNothing) {
  Loop l;
  for (int i = 0; i < 10; ++i) l.tick();  // the stance is taken, the workspaces sized
  ASSERT_EQ(l.supervisor.mode(), ControlMode::kBalancing);
  long total = 0;
  for (int i = 0; i < 1000; ++i) total += l.tick();
  EXPECT_EQ(l.supervisor.mode(), ControlMode::kBalancing) << l.supervisor.message();
  EXPECT_EQ(total, 0) << "heap allocations in 1000 ticks of double-support balancing";
}

TEST(TickAllocations, FollowingAPlanAcrossAContactSwitchAllocatesNothing) {
  Loop l;
  for (int i = 0; i < 10; ++i) l.tick();
  const ContactSet feet = l.loop.current_feet();
  Contact l2 = testing::sole_contact("l_sole", "L2");
  l2.pose.p = Vec3(0.36, feet[0].pose.p.y(), 0.05);
  const SequencePlan plan = l.loop.plan(build_contact_sequence(feet, {l2}, {}), testing::stairs_obstacles());
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_EQ(l.supervisor.follow(plan, 1), "");
  // plan time of the first contact switch: the first waypoint in another contact set
  const auto& wps = l.supervisor.follower()->reference().plan().waypoints;
  double t_switch = -1;
  for (const auto& w : wps)
    if (w.contact_set != wps.front().contact_set) {
      t_switch = w.time;
      break;
    }
  ASSERT_GT(t_switch, 1.0);
  while (l.supervisor.follower()->time() < t_switch - 0.5) {
    l.tick();
    ASSERT_EQ(l.supervisor.mode(), ControlMode::kFollowing) << l.supervisor.message();
  }
  long total = 0;
  std::set<int> sets;
  for (int i = 0; i < 1000; ++i) {
    const ControlTick* t = nullptr;
    total += l.tick(&t);
    sets.insert(t->contact_set);
  }
  EXPECT_EQ(l.supervisor.mode(), ControlMode::kFollowing) << l.supervisor.message();
  EXPECT_GE(sets.size(), 2u) << "the counted ticks did not cross a contact switch";
  EXPECT_EQ(total, 0) << "heap allocations in 1000 ticks following a plan across a contact switch";
}

}  // namespace
}  // namespace mc
