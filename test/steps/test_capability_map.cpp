// Sec. III-A: candidates of the capability map validated by the stance IK with the constraints
// of Sec. V-A, on TORO.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "mc/model/urdf_loader.hpp"
#include "mc/steps/capability_map.hpp"

namespace mc {
namespace {

const Model& toro() {
  static const Model m = load_urdf_file(std::string(MC_CONFIG_DIR) + "/robots/toro/toro.urdf");
  return m;
}

// TORO's soles as its controller sees them (config/services/whole_body_ctrl.yaml).
CapabilityOptions toro_options() {
  CapabilityOptions o;
  o.stance.singular_joints = {"l_knee", "r_knee"};
  o.sole_contact.friction = 0.7, o.sole_contact.torsional_friction = 0.02, o.sole_contact.min_normal_force = 10;
  o.sole_contact.rect_min = {-0.09, -0.045}, o.sole_contact.rect_max = {0.09, 0.045};
  return o;
}

TEST(CapabilityMap, AStepIsReachableAndAnImpossibleOneSaysWhy) {
  CapabilityValidator v(toro(), toro_options());
  const auto t0 = std::chrono::steady_clock::now();
  const CandidateVerdict step = v.validate({0.2, 0.2, 0.0, 0.1});
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_TRUE(step.reachable) << step.reason;
  std::printf("one candidate validated in %.1f ms\n", ms);
  const CandidateVerdict far = v.validate({1.6, 0.2, 0.0, 0.0});  // a 1.6 m stride: beyond two legs' length
  EXPECT_FALSE(far.reachable);
  EXPECT_NE(far.reason.find("the CoM over the stance foot"), std::string::npos) << far.reason;
  const CandidateVerdict high = v.validate({0.1, 0.2, 0.6, 0.0});  // a 0.6 m step up
  EXPECT_FALSE(high.reachable) << "a 0.6 m step up";
  const CandidateVerdict crossed = v.validate({0.0, 0.02, 0.0, 0.0});  // the soles inside each other
  EXPECT_FALSE(crossed.reachable) << "self-collision of the feet";
}

TEST(CapabilityMap, IsTheSameOnOneOrTwoThreadsAndSurvivesASaveAndLoad) {
  CapabilityGrid g;
  g.resolution = 0.6, g.x_min = 0.0, g.x_max = 1.2, g.y_min = 0.2, g.y_max = 0.2, g.z_min = 0, g.z_max = 0;
  g.headings = 2, g.heading_span = 0.2;
  ASSERT_EQ(g.candidates().size(), 3u * 1u * 1u * 2u);
  const CapabilityMap one = build_capability_map(toro(), "hash-a", toro_options(), g, 1);
  const CapabilityMap two = build_capability_map(toro(), "hash-a", toro_options(), g, 2);
  ASSERT_EQ(one.reachable.size(), two.reachable.size());
  EXPECT_GT(one.reachable.size(), 0u);
  EXPECT_LT(one.reachable.size(), g.candidates().size()) << "a 1.2 m stride is too far";
  for (size_t i = 0; i < one.reachable.size(); ++i) EXPECT_EQ(one.reachable[i].dx, two.reachable[i].dx);
  const std::string path = ::testing::TempDir() + "/capability.txt";
  one.save(path);
  {  // the grid's candidates as bits
    std::ifstream f(path);
    std::string line;
    for (int i = 0; i < 4; ++i) std::getline(f, line);
    EXPECT_NE(line.find(" bits"), std::string::npos) << line;
  }
  const CapabilityMap back = CapabilityMap::load(path);
  EXPECT_EQ(back.key, one.key);
  EXPECT_EQ(back.model_hash, "hash-a");
  ASSERT_EQ(back.reachable.size(), one.reachable.size());
  EXPECT_EQ(back.reachable.back().dyaw, one.reachable.back().dyaw);
  // The key follows the model and the options.
  CapabilityOptions other = toro_options();
  other.sole_contact.friction = 0.5;
  EXPECT_NE(toro_options().key("hash-a", g), toro_options().key("hash-b", g));
  EXPECT_NE(toro_options().key("hash-a", g), other.key("hash-a", g));
  EXPECT_EQ(toro_options().key("hash-a", g), one.key);
}

// A built map is a bit per candidate of its grid (TORO's 123 930: 31 kB); a step set off the
// grid (a test's) lists its candidates; both come back exactly; broken bits name their line.
TEST(CapabilityMap, SavesTheGridsBitsOrItsCandidatesAndSaysWhatIsBroken) {
  CapabilityMap m;
  m.key = "k", m.model_hash = "h", m.validated = 123930;
  const std::vector<StepCandidate> all = m.grid.candidates();
  ASSERT_EQ(all.size(), 123930u);
  for (size_t i = 0; i < all.size(); i += 7) m.reachable.push_back(all[i]);
  const std::string bits = ::testing::TempDir() + "/capability_bits.txt";
  m.save(bits);
  std::ifstream size(bits, std::ios::ate);
  EXPECT_LT(static_cast<long>(size.tellg()), 40000L) << "a bit per candidate";
  const CapabilityMap b = CapabilityMap::load(bits);
  ASSERT_EQ(b.reachable.size(), m.reachable.size());
  for (size_t i = 0; i < b.reachable.size(); ++i) {
    EXPECT_EQ(b.reachable[i].dx, m.reachable[i].dx);
    EXPECT_EQ(b.reachable[i].dyaw, m.reachable[i].dyaw);
  }
  CapabilityMap off = m;
  off.reachable = {{0.1, 0.2, 0.0, 0.123}, {0.0125, 0.3, -0.01, 0.0}};  // not on the grid
  const std::string list = ::testing::TempDir() + "/capability_list.txt";
  off.save(list);
  const CapabilityMap l = CapabilityMap::load(list);
  ASSERT_EQ(l.reachable.size(), 2u);
  EXPECT_EQ(l.reachable[0].dyaw, 0.123);
  EXPECT_EQ(l.reachable[1].dx, 0.0125);
  // A hex line with a letter that is not one.
  std::string text;
  {
    std::ifstream f(bits);
    text.assign(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  size_t fifth = 0;
  for (int i = 0; i < 4; ++i) fifth = text.find('\n', fifth) + 1;
  text[fifth + 3] = 'x';
  const std::string broken = ::testing::TempDir() + "/capability_broken.txt";
  std::ofstream(broken) << text;
  try {
    CapabilityMap::load(broken);
    ADD_FAILURE() << "a broken bit line was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("capability_broken.txt:5: not a hex digit: 'x'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace mc
