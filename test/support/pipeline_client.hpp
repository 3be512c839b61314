// The test's end of the bus when the whole pipeline runs: what the controller says
// (CONTROLLER_STATUS, with whether it ever held or fell), the latest state and plan, every
// service's MC_STATUS messages as they change, and waiting on a condition while listening.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "mc/channels.hpp"
#include "mc/controller_status_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace mc::testing {

struct PipelineClient {
  lcm::LCM lcm;
  mc::controller_status_t status{};
  int statuses = 0, states = 0;
  mc::robot_state_t state{};
  mc::whole_body_plan_t plan{};
  bool held = false, fallen = false;
  std::vector<std::string> reports;  // "name: message" of every service, on change

  explicit PipelineClient(const std::string& url) : lcm(url) {
    lcm.subscribeFunction<mc::service_status_t, PipelineClient*>(
        mc::channels::MC_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s, PipelineClient* c) {
          const std::string r = s->name + ": " + s->message;
          if (c->reports.empty() || c->reports.back() != r) c->reports.push_back(r);
        },
        this);
    lcm.subscribeFunction<mc::controller_status_t, PipelineClient*>(
        mc::channels::CONTROLLER_STATUS,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::controller_status_t* s, PipelineClient* c) {
          c->status = *s;
          ++c->statuses;
          c->held |= s->mode == mc::controller_status_t::HOLD;
          c->fallen |= s->mode == mc::controller_status_t::FALLEN;
        },
        this);
    lcm.subscribeFunction<mc::robot_state_t, PipelineClient*>(
        mc::channels::EST_ROBOT_STATE,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::robot_state_t* s, PipelineClient* c) {
          c->state = *s;
          ++c->states;
        },
        this);
    lcm.subscribeFunction<mc::whole_body_plan_t, PipelineClient*>(
        mc::channels::WHOLE_BODY_PLAN,
        [](const lcm::ReceiveBuffer*, const std::string&, const mc::whole_body_plan_t* p, PipelineClient* c) {
          c->plan = *p;
        },
        this);
  }
  bool wait(const std::function<bool()>& pred, double timeout) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
    while (!pred() && std::chrono::steady_clock::now() < end) lcm.handleTimeout(10);
    return pred();
  }
  void listen(double seconds) {
    wait([] { return false; }, seconds);
  }
  // Starts the loop of a lockstep simulation and its controller: a RESET publishes the first state
  // (sent until the controller answers, which it does once it has the model), and one more starts
  // the robot from the scene's stance, balanced. False when the controller never answered.
  bool start_loop(double settle) {
    mc::sim_command_t reset{};
    reset.command = mc::sim_command_t::RESET;
    reset.base_pose.orientation[0] = 1;
    bool running = false;
    for (int attempt = 0; attempt < 20 && !running; ++attempt) {
      lcm.publish(mc::channels::SIM_COMMAND, &reset);
      running = wait([&] { return statuses > 0; }, 0.5);
    }
    lcm.publish(mc::channels::SIM_COMMAND, &reset);
    listen(settle);
    return running;
  }
  std::string all_reports() const {
    std::string out;
    for (const auto& r : reports) out += r + "\n";
    return out;
  }
};

}  // namespace mc::testing
