// The service runtime in one process over LCM's memq:// provider: checks of received messages,
// status reports, refusal to publish garbage, timers and the latest-message helper.
#include <gtest/gtest.h>

#include <cmath>

#include "mc/msg_testing.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/runtime/service.hpp"

namespace {

using mc::rt::Service;

struct Harness {
  Service svc{{"test_service", "memq://", ""}, mc::rt::Config()};
  std::vector<mc::service_status_t> statuses;
  std::vector<mc::robot_state_t> states;

  Harness() {
    svc.subscribe<mc::service_status_t>(
        mc::channels::MC_STATUS,
        [this](const mc::service_status_t& s, const mc::rt::Received&) { statuses.push_back(s); });
    svc.subscribe<mc::robot_state_t>(
        mc::channels::EST_ROBOT_STATE,
        [this](const mc::robot_state_t& s, const mc::rt::Received&) { states.push_back(s); },
        [](const mc::robot_state_t& s) {
          for (const auto& n : s.joint_name)
            if (n == "bogus_joint") return std::string("unknown joint name '") + n + "'";
          return std::string();
        });
    svc.listen();
  }

  void publish_raw(const std::vector<uint8_t>& b) {
    svc.lcm().publish(mc::channels::EST_ROBOT_STATE, b.data(), static_cast<unsigned>(b.size()));
  }
  // Spins until a status whose message contains `text` arrives.
  bool status_says(const std::string& text, double timeout = 1.0) {
    return svc.spin_until(
        [&] {
          for (const auto& s : statuses)
            if (s.message.find(text) != std::string::npos) return true;
          return false;
        },
        timeout);
  }
};

mc::robot_state_t valid_state() {
  mc::robot_state_t s{};
  mc::msg::Filler f(1, mc::msg::Filler::Size::kRandom);
  mc::msg::fill(s, f);
  return s;
}

std::vector<uint8_t> encode(const mc::robot_state_t& s) {
  std::vector<uint8_t> b(static_cast<size_t>(s.getEncodedSize()));
  s.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

TEST(Service, DeliversValidMessages) {
  Harness h;
  h.svc.publish(mc::channels::EST_ROBOT_STATE, valid_state());
  ASSERT_TRUE(h.svc.spin_until([&] { return !h.states.empty(); }, 1.0));
  EXPECT_EQ(h.svc.counters().rejected, 0);
  EXPECT_EQ(h.svc.state(), Service::State::kOk);
}

TEST(Service, DeliverFeedsOnlyTheHandleHandlersThroughTheSameChecks) {
  Harness h;  // its EST_ROBOT_STATE handler is a bus subscription
  std::vector<mc::robot_state_t> local;
  std::vector<int64_t> times;
  h.svc.handle<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE,
                                  [&](const mc::robot_state_t& s, const mc::rt::Received& r) {
                                    local.push_back(s);
                                    times.push_back(r.receive_utime);
                                  });
  const auto bytes = encode(valid_state());
  h.svc.deliver(mc::channels::EST_ROBOT_STATE, bytes.data(), bytes.size(), 42);
  ASSERT_EQ(local.size(), 1u);
  EXPECT_EQ(times[0], 42);
  EXPECT_EQ(local[0].joint_name, valid_state().joint_name);
  EXPECT_TRUE(h.states.empty()) << "deliver() reached a bus subscription";
  auto truncated = bytes;
  truncated.resize(bytes.size() - 5);
  h.svc.deliver(mc::channels::EST_ROBOT_STATE, truncated.data(), truncated.size(), 43);
  EXPECT_EQ(local.size(), 1u);
  EXPECT_EQ(h.svc.counters().rejected, 1);
  h.svc.deliver("NOBODY_LISTENS", bytes.data(), bytes.size(), 44);  // nothing to call: nothing happens
  // From the bus: the subscription, not the handle() handler.
  h.svc.publish(mc::channels::EST_ROBOT_STATE, valid_state());
  ASSERT_TRUE(h.svc.spin_until([&] { return !h.states.empty(); }, 1.0));
  EXPECT_EQ(local.size(), 1u);
}

TEST(Service, RejectsTruncatedNanOversizedAndUnknownNamesAndKeepsServing) {
  Harness h;
  auto bytes = encode(valid_state());
  bytes.resize(bytes.size() - 5);
  h.publish_raw(bytes);
  EXPECT_TRUE(h.status_says("rejected a message on EST_ROBOT_STATE: malformed: ")) << "truncated";

  auto nan_state = valid_state();
  nan_state.base_twist.linear[1] = std::nan("");
  h.publish_raw(encode(nan_state));
  EXPECT_TRUE(h.status_says("EST_ROBOT_STATE: invalid: base_twist.linear[1] is not finite"));

  auto big = valid_state();
  big.num_joints = 500;
  big.joint_name.assign(500, "j"), big.joint_position.assign(500, 0.0);
  big.joint_velocity.assign(500, 0.0), big.joint_effort.assign(500, 0.0);
  h.publish_raw(encode(big));
  EXPECT_TRUE(h.status_says("EST_ROBOT_STATE: malformed: num_joints = 500 outside [0, 128]"));

  auto unknown = valid_state();
  unknown.joint_name.at(0) = "bogus_joint";
  h.publish_raw(encode(unknown));
  EXPECT_TRUE(h.status_says("invalid: unknown joint name 'bogus_joint'"));

  EXPECT_TRUE(h.states.empty());
  EXPECT_EQ(h.svc.counters().rejected, 4);
  EXPECT_EQ(h.svc.state(), Service::State::kDegraded);

  // Still serving.
  h.svc.publish(mc::channels::EST_ROBOT_STATE, valid_state());
  EXPECT_TRUE(h.svc.spin_until([&] { return h.states.size() == 1; }, 1.0));
  const auto& last = h.statuses.back();
  EXPECT_EQ(last.messages_rejected, 4);
}

TEST(Service, RefusesToPublishAnInvalidMessage) {
  Harness h;
  auto s = valid_state();
  s.joint_position.pop_back();  // size no longer matches num_joints
  EXPECT_FALSE(h.svc.publish(mc::channels::EST_ROBOT_STATE, s));
  EXPECT_EQ(h.svc.state(), Service::State::kError);
  EXPECT_TRUE(h.status_says("refused to publish an invalid message on EST_ROBOT_STATE: joint_position has"));
  h.svc.spin_once(0.05);
  EXPECT_TRUE(h.states.empty());
}

TEST(Service, HeartbeatCarriesNameAndCounters) {
  Harness h;
  h.svc.publish(mc::channels::EST_ROBOT_STATE, valid_state());
  ASSERT_TRUE(h.svc.spin_until([&] { return h.statuses.size() >= 2; }, 2.5));  // the first at start, then 1 Hz
  const auto& s = h.statuses.back();
  EXPECT_EQ(s.name, "test_service");
  EXPECT_EQ(s.pid, getpid());
  EXPECT_GE(s.messages_published, 1);
  EXPECT_GE(s.uptime, 0.9);
}

// The first heartbeat is published when the service subscribes, before it handles a message,
// and carries what was reported before: a log's messages before it were not heard (replays
// start there).
TEST(Service, FirstHeartbeatComesWithTheSubscriptionsBeforeAnyMessage) {
  Service svc{{"test_service", "memq://", ""}, mc::rt::Config()};
  std::vector<mc::service_status_t> statuses;
  int states = 0;
  svc.subscribe<mc::service_status_t>(
      mc::channels::MC_STATUS, [&](const mc::service_status_t& s, const mc::rt::Received&) { statuses.push_back(s); });
  svc.subscribe<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE,
                                   [&](const mc::robot_state_t&, const mc::rt::Received&) { ++states; });
  svc.report("a warning before it listens");
  const auto bytes = encode(valid_state());
  svc.lcm().publish(mc::channels::EST_ROBOT_STATE, bytes.data(), static_cast<unsigned>(bytes.size()));  // not heard
  EXPECT_EQ(svc.counters().published, 0);
  // its first publish makes it listen (an answer may come at once), then sends
  svc.publish(mc::channels::EST_ROBOT_STATE, valid_state());
  ASSERT_TRUE(svc.spin_until([&] { return states == 1 && !statuses.empty(); }, 1.0));
  EXPECT_EQ(statuses.front().messages_received, 0) << "the first heartbeat came after a message was handled";
  EXPECT_NE(statuses.front().message.find("a warning before it listens"), std::string::npos)
      << statuses.front().message;
  EXPECT_EQ(statuses.front().state, mc::service_status_t::DEGRADED);
  svc.spin_once(0.05);
  EXPECT_EQ(states, 1) << "a message published before the subscriptions was heard";
}

TEST(Service, TimersKeepTheirPeriod) {
  Harness h;
  int ticks = 0;
  h.svc.every(0.02, [&] { ++ticks; });
  const auto start = mc::rt::Clock::now();
  h.svc.spin_until([&] { return ticks >= 10; }, 2.0);
  const double elapsed = std::chrono::duration<double>(mc::rt::Clock::now() - start).count();
  EXPECT_EQ(ticks, 10);
  EXPECT_GE(elapsed, 0.2 - 1e-3);  // never early
}

TEST(Service, KeepLatestHoldsOnlyTheNewest) {
  Harness h;
  const auto& latest = h.svc.keep_latest<mc::robot_state_t>(mc::channels::EST_ROBOT_STATE);
  EXPECT_FALSE(latest.has());
  EXPECT_TRUE(std::isinf(latest.age()));
  for (int i = 0; i < 5; ++i) {
    auto s = valid_state();
    s.utime = i;
    h.svc.publish(mc::channels::EST_ROBOT_STATE, s);
  }
  h.svc.spin_until([&] { return latest.count() == 5; }, 1.0);
  ASSERT_TRUE(latest.has());
  EXPECT_EQ(latest.get().utime, 4);
  EXPECT_LT(latest.age(), 1.0);
}

TEST(Service, SpinUntilTimesOut) {
  Harness h;
  const auto start = mc::rt::Clock::now();
  EXPECT_FALSE(h.svc.spin_until([] { return false; }, 0.1));
  const double elapsed = std::chrono::duration<double>(mc::rt::Clock::now() - start).count();
  EXPECT_GE(elapsed, 0.1);
  EXPECT_LT(elapsed, 0.5);
}

TEST(Service, CommonFlags) {
  const mc::rt::ServiceInfo info{"svc", "test"};
  bool help = false;
  const char* argv1[] = {"svc", "--lcm-url", "memq://", "--config=x.yaml", "--name", "other"};
  const auto o = mc::rt::parse_options(info, 6, const_cast<char**>(argv1), help);
  EXPECT_EQ(o.lcm_url, "memq://");
  EXPECT_EQ(o.config_file, "x.yaml");
  EXPECT_EQ(o.name, "other");
  EXPECT_FALSE(help);
  const char* argv2[] = {"svc", "--bogus"};
  EXPECT_THROW(mc::rt::parse_options(info, 2, const_cast<char**>(argv2), help), std::invalid_argument);
  const char* argv3[] = {"svc", "--config"};
  EXPECT_THROW(mc::rt::parse_options(info, 2, const_cast<char**>(argv3), help), std::invalid_argument);
  const char* argv4[] = {"svc", "--help"};
  mc::rt::parse_options(info, 2, const_cast<char**>(argv4), help);
  EXPECT_TRUE(help);
  // a 10 000-character name made every heartbeat oversized: the service vanished from `mc status`
  const std::string long_name(10000, 'x');
  const char* argv5[] = {"svc", "--name", long_name.c_str()};
  try {
    mc::rt::parse_options(info, 3, const_cast<char**>(argv5), help);
    ADD_FAILURE() << "a 10000-character name was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("at most 64 characters"), std::string::npos) << e.what();
  }
}

// lcm-gen 1.3.1 does not resize an array whose new length is 0: a subscription that decoded
// into its last message kept the old elements (channel_monitor then rejected whole_body_ctrl's
// own CONTROLLER_STATUS). For every type: a maximal message, then an empty one, through one
// subscription: the second arrives equal to a fresh decode of its bytes.
TEST(Service, EveryTypeDecodesAnEmptyMessageAfterAFullOneAsFresh) {
  int types = 0;
  mc::msg::for_each_type([&](auto tag, const char* name) {
    using T = typename decltype(tag)::type;
    SCOPED_TRACE(name);
    ++types;
    Service svc{{"test_service", "memq://", ""}, mc::rt::Config()};
    std::vector<T> received;
    svc.subscribe<T>("TYPE_UNDER_TEST", [&](const T& m, const mc::rt::Received&) { received.push_back(m); });
    svc.listen();
    for (auto size : {mc::msg::Filler::Size::kRandom, mc::msg::Filler::Size::kEmpty}) {
      mc::msg::Filler f(5, size);
      T m{};
      mc::msg::fill(m, f);
      std::vector<uint8_t> b(static_cast<size_t>(m.getEncodedSize()));
      m.encode(b.data(), 0, static_cast<int>(b.size()));
      svc.lcm().publish("TYPE_UNDER_TEST", b.data(), static_cast<unsigned>(b.size()));
    }
    ASSERT_TRUE(svc.spin_until([&] { return received.size() == 2; }, 2.0)) << svc.counters().rejected << " rejected";
    mc::msg::Filler f(5, mc::msg::Filler::Size::kEmpty);
    T fresh{};
    mc::msg::fill(fresh, f);
    std::string diff;
    EXPECT_TRUE(mc::msg::equal(fresh, received[1], diff)) << "differs at " << diff;
  });
  EXPECT_EQ(types, 28);
}

}  // namespace
