// The paper's experiment in closed loop (Sec. VII) over seeds, with the stairs' friction and step
// height each varied by up to 10%: plan with the sequence planner, execute with the balancing
// controller in the Bullet simulation at 1 kHz. Success: no fall, both feet within 3 cm of the
// top-step footholds. BENCH: success rate, worst contact slide.
#include <cstdio>
#include <cstdlib>
#include <random>

#include "closed_loop_fixture.hpp"
#include "stairs_fixture.hpp"

int main() {
  const int seeds = std::getenv("MC_BENCH_RUNS") ? std::atoi(std::getenv("MC_BENCH_RUNS")) : 10;
  int ok = 0;
  double worst_slide = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    std::mt19937_64 rng(static_cast<uint64_t>(seed));
    std::uniform_real_distribution<double> vary(0.9, 1.1);
    const double friction = vary(rng), height = vary(rng);
    mc::Scene scene = mc::load_scene(std::string(MC_CONFIG_DIR) + "/scenes/stairs_paper.yaml");
    for (auto& s : scene.shapes) {
      s.friction *= friction;
      if (s.name.rfind("step_", 0) == 0) s.size.z() *= height, s.pose.p.z() *= height;
    }
    mc::testing::ClosedLoop loop(scene);
    const mc::ContactSet feet = loop.current_feet();
    std::vector<mc::Contact> steps, hands;
    for (int i = 1; i <= 3; ++i)
      for (const bool left : {true, false}) {
        mc::Contact c =
            mc::testing::sole_contact(left ? "l_sole" : "r_sole", (left ? "L" : "R") + std::to_string(i + 1));
        c.pose.p = mc::Vec3(0.36 + 0.22 * (i - 1), left ? 0.095 : -0.095, 0.05 * i * height);
        c.friction = 0.875 * 0.8 * friction;  // the planner's margin on the surface's friction
        steps.push_back(c);
      }
    for (double x : {0.20, 0.64, 1.08})
      hands.push_back(mc::testing::rail_contact("H" + std::to_string(hands.size() + 1), x));
    mc::CollisionChecker checker(loop.model, loop.obstacles(), mc::Configuration::neutral(loop.model));
    mc::SequencePlanOptions o;
    o.stance = mc::testing::toro_stance_options();
    o.stance.seed = o.path.seed = static_cast<uint64_t>(seed);
    mc::Data d(loop.model);
    const mc::SequencePlan plan =
        mc::plan_sequence(loop.model, &checker, mc::build_contact_sequence(feet, steps, hands),
                          mc::to_com_configuration(loop.model, d, loop.sim.state().config), o);
    bool success = false;
    double slide = 0;
    if (plan.ok) {
      const auto r = loop.follow(plan);
      slide = r.max_slide;
      success = !r.fell && (r.final_left.p - steps[4].pose.p).norm() < 0.03 &&
                (r.final_right.p - steps[5].pose.p).norm() < 0.03;
    }
    ok += success;
    worst_slide = std::max(worst_slide, slide);
    std::fprintf(stderr, "seed %d: friction x%.3f, height x%.3f: %s (slide %.4f m)%s\n", seed, friction, height,
                 success ? "climbed" : "failed", slide, plan.ok ? "" : (" plan: " + plan.message).c_str());
  }
  std::printf("BENCH climb_stairs_paper_varied_success %.0f %%\n", 100.0 * ok / seeds);
  std::printf("BENCH climb_stairs_paper_varied_max_slide %.4f m\n", worst_slide);
  return 0;
}
