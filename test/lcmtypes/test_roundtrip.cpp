// Every LCM type: encode/decode round trips with empty, random and maximum-size arrays, and
// the generated wire check against LCM's own decoder on truncated and corrupted buffers.
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mc/msg_testing.hpp"

namespace {

using mc::msg::Filler;
using Bytes = std::vector<uint8_t>;

template <class T>
Bytes encode(const T& m) {
  Bytes b(static_cast<size_t>(m.getEncodedSize()));
  EXPECT_EQ(m.encode(b.data(), 0, static_cast<int>(b.size())), static_cast<int>(b.size()));
  return b;
}

template <class T>
void round_trip(Filler::Size size, uint64_t seed, const char* name) {
  SCOPED_TRACE(std::string(name) + " seed " + std::to_string(seed));
  Filler f(seed, size);
  T original{};
  mc::msg::fill(original, f);
  std::string err;
  ASSERT_TRUE(mc::msg::validate(original, err)) << err;
  const Bytes bytes = encode(original);
  ASSERT_TRUE(mc::msg::wire_check(mc::msg::Tag<T>{}, bytes.data(), bytes.size(), err)) << err;
  T decoded{};
  ASSERT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()));
  std::string diff;
  EXPECT_TRUE(mc::msg::equal(original, decoded, diff)) << "differs at " << diff;
  EXPECT_TRUE(mc::msg::validate(decoded, err)) << err;
}

TEST(LcmTypes, EveryTypeRoundTripsEmptyRandomAndMaximal) {
  int types = 0;
  mc::msg::for_each_type([&](auto tag, const char* name) {
    using T = typename decltype(tag)::type;
    ++types;
    round_trip<T>(Filler::Size::kEmpty, 1, name);
    for (uint64_t seed = 0; seed < 20; ++seed) round_trip<T>(Filler::Size::kRandom, seed, name);
    round_trip<T>(Filler::Size::kMax, 7, name);
  });
  EXPECT_EQ(types, 28);
}

TEST(LcmTypes, MaximalArraysAreAtTheirLimit) {
  Filler f(3, Filler::Size::kMax);
  mc::robot_state_t s{};
  mc::msg::fill(s, f);
  EXPECT_EQ(s.num_joints, 128);
  EXPECT_EQ(s.joint_name.size(), 128u);
  EXPECT_EQ(s.robot_name.size(), 256u);
  mc::depth_image_t d{};
  mc::msg::fill(d, f);
  EXPECT_EQ(d.data.size(), 33554432u);
}

// Every proper prefix of an encoded message is rejected by the wire check, as by LCM's decoder.
TEST(LcmTypes, WireCheckRejectsEveryTruncation) {
  mc::msg::for_each_message_type([&](auto tag, const char* name) {
    using T = typename decltype(tag)::type;
    Filler f(11, Filler::Size::kRandom);
    T m{};
    mc::msg::fill(m, f);
    const Bytes bytes = encode(m);
    for (size_t len = 0; len < bytes.size(); ++len) {
      std::string err;
      ASSERT_FALSE(mc::msg::wire_check(tag, bytes.data(), len, err)) << name << " accepted " << len << " bytes";
      ASSERT_FALSE(err.empty());
    }
  });
}

// Differential check against LCM's decoder: whatever the wire check accepts, LCM decodes
// exactly, consuming every byte. Corruptions hit length fields, strings and payload alike.
TEST(LcmTypes, WireCheckNeverAcceptsWhatLcmCannotDecode) {
  std::mt19937_64 rng(5);
  int accepted = 0, rejected = 0;
  mc::msg::for_each_message_type([&](auto tag, const char* name) {
    using T = typename decltype(tag)::type;
    for (int trial = 0; trial < 200; ++trial) {
      Filler f(trial, Filler::Size::kRandom);
      T m{};
      mc::msg::fill(m, f);
      Bytes bytes = encode(m);
      const int flips = 1 + static_cast<int>(rng() % 3);
      for (int k = 0; k < flips; ++k) bytes[8 + rng() % (bytes.size() - 8)] ^= static_cast<uint8_t>(1u << (rng() % 8));
      std::string err;
      if (mc::msg::wire_check(tag, bytes.data(), bytes.size(), err)) {
        ++accepted;
        T decoded{};
        ASSERT_EQ(decoded.decode(bytes.data(), 0, static_cast<int>(bytes.size())), static_cast<int>(bytes.size()))
            << name << " trial " << trial;
      } else {
        ++rejected;
      }
    }
  });
  // Most flips land in payload bytes and stay decodable; some break lengths or strings.
  EXPECT_GT(accepted, 0);
  EXPECT_GT(rejected, 0);
}

TEST(LcmTypes, WireCheckNamesTheField) {
  mc::robot_state_t s{};
  Filler f(2, Filler::Size::kRandom);
  mc::msg::fill(s, f);
  s.num_joints = 129;
  s.joint_name.resize(129), s.joint_position.resize(129), s.joint_velocity.resize(129), s.joint_effort.resize(129);
  const Bytes bytes = encode(s);
  std::string err;
  ASSERT_FALSE(mc::msg::wire_check(mc::msg::Tag<mc::robot_state_t>{}, bytes.data(), bytes.size(), err));
  EXPECT_EQ(err, "num_joints = 129 outside [0, 128]");

  mc::pose_t p{};
  const Bytes other = encode(p);
  ASSERT_FALSE(mc::msg::wire_check(mc::msg::Tag<mc::robot_state_t>{}, other.data(), other.size(), err));
  EXPECT_NE(err.find("fingerprint"), std::string::npos);
}

TEST(LcmTypes, ValidateFindsNonFiniteNumbersAndBadSizes) {
  mc::robot_state_t s{};
  Filler f(4, Filler::Size::kRandom);
  mc::msg::fill(s, f);
  s.num_joints = 2;
  s.joint_name = {"a", "b"};
  s.joint_position = {0.1, 0.2};
  s.joint_velocity = {0, 0};
  s.joint_effort = {0, std::numeric_limits<double>::quiet_NaN()};
  std::string err;
  ASSERT_FALSE(mc::msg::validate(s, err));
  EXPECT_EQ(err, "joint_effort[1] is not finite");

  s.joint_effort = {0, 0};
  s.base_pose.orientation[0] = 2;
  ASSERT_FALSE(mc::msg::validate(s, err));
  EXPECT_EQ(err, "base_pose.orientation is not a unit quaternion");

  s.base_pose.orientation[0] = 1,
  s.base_pose.orientation[1] = s.base_pose.orientation[2] = s.base_pose.orientation[3] = 0;
  s.joint_velocity = {0};
  ASSERT_FALSE(mc::msg::validate(s, err));
  EXPECT_NE(err.find("joint_velocity has a level of 1 elements but num_joints = 2"), std::string::npos) << err;

  mc::support_surface_t surface{};
  mc::msg::fill(surface, f);
  surface.num_points = 1;
  surface.boundary = {{0.0, 1.0}};
  ASSERT_FALSE(mc::msg::validate(surface, err));
  EXPECT_NE(err.find("boundary"), std::string::npos) << err;
}

}  // namespace
