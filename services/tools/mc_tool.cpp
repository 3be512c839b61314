// mc_tool: small LCM helpers behind scripts/mc.
//   mc_tool status [--timeout S] [--lcm-url URL]   latest MC_STATUS heartbeat of each service
//   mc_tool logdump FILE                            one line per event: channel, bytes, FNV-1a of the payload,
//                                                   the decoded message's summary
//   mc_tool reset [--lcm-url URL]                   the simulator back to its scene's initial state
//   mc_tool plan [--seed N] [--timeout S] [--lcm-url URL]
//                                                   asks contact_planner for the scene's task (FROM_SCENE)
//                                                   and prints the answer; exit 0 when a plan came back OK
//   mc_tool go --goal X,Y,Z[,YAW] [--seed N] [--timeout S] [--lcm-url URL]
//                                                   gives the mission its goal stance and follows MISSION_STATUS;
//                                                   exit 0 when the goal is reached
#include <lcm/lcm.h>
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>

#include "mc/channels.hpp"
#include "mc/contact_plan_request_t.hpp"
#include "mc/mission_goal_t.hpp"
#include "mc/mission_status_t.hpp"
#include "mc/msg_check.hpp"
#include "mc/msg_summary.hpp"
#include "mc/service_status_t.hpp"
#include "mc/sim_command_t.hpp"
#include "mc/whole_body_plan_t.hpp"

namespace {

// The usage with what each command does: on stdout for --help (exit 0), on stderr otherwise.
int usage(FILE* to = stderr) {
  std::fprintf(to,
               "usage: mc_tool COMMAND [ARGS]: small LCM helpers behind scripts/mc\n"
               "  status [--timeout SECONDS] [--lcm-url URL]\n"
               "      the latest MC_STATUS heartbeat of each service, a line each\n"
               "  logdump FILE\n"
               "      one line per event of an LCM log: channel, bytes, FNV-1a of the payload and the\n"
               "      decoded message's scalars, strings (cut) and array lengths\n"
               "      (decoded messages: scripts/mc echo CHANNEL FILE)\n"
               "  reset [--lcm-url URL]\n"
               "      the simulator back to its scene's initial state\n"
               "  plan [--seed N] [--timeout SECONDS] [--lcm-url URL]\n"
               "      asks contact_planner for the scene's task and prints the answer (exit 0: a plan)\n"
               "  go --goal X,Y,Z[,YAW] [--seed N] [--timeout SECONDS] [--lcm-url URL]\n"
               "      gives the mission a goal stance (the soles' midpoint, world frame) and prints its\n"
               "      progress until it is reached (exit 0) or failed (exit 1)\n");
  return to == stderr ? 2 : 0;
}

const char* state_name(int8_t s) {
  switch (s) {
    case mc::service_status_t::OK: return "ok";
    case mc::service_status_t::DEGRADED: return "degraded";
    case mc::service_status_t::ERROR: return "error";
    case mc::service_status_t::STOPPING: return "stopping";
  }
  return "?";
}

// Whether LCM opened; says why not.
bool usable(lcm::LCM& lcm) {
  if (lcm.good()) return true;
  std::fprintf(stderr, "mc_tool: cannot open LCM (run scripts/mc setup)\n");
  return false;
}

int status(int argc, char** argv) {
  double timeout = 1.5;
  std::string url;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--timeout" && i + 1 < argc)
      timeout = std::atof(argv[++i]);
    else if (a == "--lcm-url" && i + 1 < argc)
      url = argv[++i];
    else
      return usage();
  }
  lcm::LCM lcm(url);
  if (!usable(lcm)) return 1;
  struct Seen {
    mc::service_status_t msg;
    std::chrono::steady_clock::time_point at;
  };
  std::map<std::string, Seen> latest;
  struct Ctx {
    std::map<std::string, Seen>* latest;
  } ctx{&latest};
  lcm.subscribeFunction<Ctx*>(
      mc::channels::MC_STATUS,
      [](const lcm::ReceiveBuffer* rb, const std::string&, Ctx* c) {
        std::string err;
        mc::service_status_t s;
        if (!mc::msg::wire_check(mc::msg::Tag<mc::service_status_t>{}, rb->data, rb->data_size, err)) return;
        if (s.decode(rb->data, 0, static_cast<int>(rb->data_size)) < 0) return;
        (*c->latest)[s.name] = {s, std::chrono::steady_clock::now()};
      },
      &ctx);
  const auto start = std::chrono::steady_clock::now();
  const auto end =
      start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(timeout));
  while (std::chrono::steady_clock::now() < end) {
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(end - std::chrono::steady_clock::now()).count();
    lcm.handleTimeout(static_cast<int>(std::max<long long>(1, left)));
  }
  std::printf("%-20s %-9s %8s %10s %10s %10s %9s  %s\n", "HEARTBEAT", "STATE", "PID", "RECEIVED", "PUBLISHED",
              "REJECTED", "UPTIME", "MESSAGE");
  for (const auto& [name, seen] : latest) {
    const auto& s = seen.msg;
    std::printf("%-20s %-9s %8d %10lld %10lld %10lld %8.0fs  %s\n", name.c_str(), state_name(s.state), s.pid,
                static_cast<long long>(s.messages_received), static_cast<long long>(s.messages_published),
                static_cast<long long>(s.messages_rejected), s.uptime, s.message.c_str());
  }
  if (latest.empty()) std::printf("(no heartbeat on MC_STATUS within %.1f s)\n", timeout);
  return 0;
}

uint64_t fnv1a64(const uint8_t* p, size_t n) {
  uint64_t h = 14695981039346656037ull;
  for (size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

int logdump(const char* path) {
  lcm_eventlog_t* log = lcm_eventlog_create(path, "r");
  if (!log) {
    std::fprintf(stderr, "mc_tool: cannot open log %s\n", path);
    return 1;
  }
  while (lcm_eventlog_event_t* e = lcm_eventlog_read_next_event(log)) {
    // channel, bytes and hash (what replays compare), then the decoded message's summary
    std::string text;
    const bool known = mc::channels::with_channel_type(e->channel, [&](auto tag) {
      using T = typename decltype(tag)::type;
      T m;
      if (m.decode(e->data, 0, e->datalen) == e->datalen)
        text = mc::msg::summary(m);
      else
        text = " (does not decode as its channel's type)";
    });
    if (!known) text = " (a channel the pipeline does not define)";
    std::printf("%s %d %016llx%s\n", e->channel, e->datalen,
                static_cast<unsigned long long>(fnv1a64(static_cast<const uint8_t*>(e->data), e->datalen)),
                text.c_str());
    lcm_eventlog_free_event(e);
  }
  lcm_eventlog_destroy(log);
  return 0;
}

int reset(int argc, char** argv) {
  std::string url;
  for (int i = 2; i < argc; ++i) {
    if (std::string(argv[i]) == "--lcm-url" && i + 1 < argc)
      url = argv[++i];
    else
      return usage();
  }
  lcm::LCM lcm(url);
  if (!usable(lcm)) return 1;
  mc::sim_command_t c{};
  c.command = mc::sim_command_t::RESET;
  c.base_pose.orientation[0] = 1;
  return lcm.publish(mc::channels::SIM_COMMAND, &c) == 0 ? 0 : 1;
}

// Requests the scene's plan until the planner has what it needs (model, scene, state), then
// waits for the answer.
int plan(int argc, char** argv) {
  double timeout = 60;
  int64_t seed = 1;
  std::string url;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--timeout" && i + 1 < argc)
      timeout = std::atof(argv[++i]);
    else if (a == "--seed" && i + 1 < argc)
      seed = std::atoll(argv[++i]);
    else if (a == "--lcm-url" && i + 1 < argc)
      url = argv[++i];
    else
      return usage();
  }
  lcm::LCM lcm(url);
  if (!usable(lcm)) return 1;
  struct Ctx {
    int64_t id = 0;
    bool done = false, planner_up = false;
    mc::whole_body_plan_t answer;
    std::string progress;  // the planner's last "request ID: transition k/N ..." of our request
  } ctx;
  lcm.subscribeFunction<mc::whole_body_plan_t, Ctx*>(
      mc::channels::WHOLE_BODY_PLAN,
      [](const lcm::ReceiveBuffer*, const std::string&, const mc::whole_body_plan_t* p, Ctx* c) {
        if (p->request_id == c->id) c->answer = *p, c->done = true;
      },
      &ctx);
  lcm.subscribeFunction<mc::service_status_t, Ctx*>(
      mc::channels::MC_STATUS,
      [](const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* st, Ctx* c) {
        if (st->name != "contact_planner") return;
        c->planner_up = true;
        // Its progress on our request, printed once per transition planned.
        const std::string mine = "request " + std::to_string(c->id) + ": transition ";
        const size_t at = c->id ? st->message.find(mine) : std::string::npos;
        if (at == std::string::npos) return;
        const std::string line = st->message.substr(at, st->message.find(';', at) - at);
        if (line != c->progress) std::printf("planning: %s\n", line.substr(mine.size() - 11).c_str());
        std::fflush(stdout);
        c->progress = line;
      },
      &ctx);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  auto left = [&] { return std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count(); };
  while (!ctx.planner_up && left() > 0) lcm.handleTimeout(50);  // it listens once it heartbeats
  while (ctx.planner_up && left() > 0) {
    mc::contact_plan_request_t r{};
    r.utime = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
                  .count();
    r.request_id = ctx.id = r.utime;
    r.mode = mc::contact_plan_request_t::FROM_SCENE;
    r.seed = seed;
    ctx.done = false;
    lcm.publish(mc::channels::CONTACT_PLAN_REQUEST, &r);
    while (!ctx.done && left() > 0) lcm.handleTimeout(50);
    if (!ctx.done) break;
    const mc::whole_body_plan_t& p = ctx.answer;
    if (p.status == mc::whole_body_plan_t::INVALID_REQUEST && p.message.find("received yet") != std::string::npos) {
      std::this_thread::sleep_for(std::chrono::milliseconds(500));  // the planner is still gathering its inputs
      continue;
    }
    if (p.status != mc::whole_body_plan_t::OK) {
      std::printf("plan failed: %s\n", p.message.c_str());
      return 1;
    }
    std::printf("plan for %s: %d contact sets, %d waypoints, %.1f s of motion, planned in %.2f s\n",
                p.robot_name.c_str(), p.sequence.num_sets, p.num_waypoints,
                p.num_waypoints ? p.waypoints.back().time : 0.0, p.planning_time);
    return 0;
  }
  std::printf("plan: no answer from contact_planner within %.0f s\n", timeout);
  return 1;
}

const char* mission_state_name(int8_t s) {
  using S = mc::mission_status_t;
  switch (s) {
    case S::IDLE: return "idle";
    case S::WAITING_FOR_MAP: return "looking";
    case S::PLANNING_STEPS: return "planning footsteps";
    case S::PLANNING_CONTACTS: return "planning contacts";
    case S::EXECUTING: return "executing";
    case S::REACHED: return "reached";
    case S::FAILED: return "failed";
  }
  return "?";
}

// Sends the goal until the mission acknowledges it, then prints each change of its status.
int go(int argc, char** argv) {
  double timeout = 1800;
  int64_t seed = 1;
  std::string url;
  double g[4] = {0, 0, 0, 0};
  bool has_goal = false;
  for (int i = 2; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--goal" && i + 1 < argc) {
      const int n = std::sscanf(argv[++i], "%lf,%lf,%lf,%lf", &g[0], &g[1], &g[2], &g[3]);
      if (n < 3) {
        std::fprintf(stderr, "mc_tool go: --goal needs X,Y,Z[,YAW], not '%s'\n", argv[i]);
        return 2;
      }
      has_goal = true;
    } else if (a == "--timeout" && i + 1 < argc) {
      timeout = std::atof(argv[++i]);
    } else if (a == "--seed" && i + 1 < argc) {
      seed = std::atoll(argv[++i]);
    } else if (a == "--lcm-url" && i + 1 < argc) {
      url = argv[++i];
    } else {
      return usage();
    }
  }
  if (!has_goal) return usage();
  lcm::LCM lcm(url);
  if (!usable(lcm)) return 1;
  struct Ctx {
    int64_t id = 0;
    bool acknowledged = false;
    int8_t state = -1;
    std::string message;
    mc::mission_status_t last{};
    int64_t first_utime = -1;  // state time of the first status of this goal
  } ctx;
  lcm.subscribeFunction<mc::mission_status_t, Ctx*>(
      mc::channels::MISSION_STATUS,
      [](const lcm::ReceiveBuffer*, const std::string&, const mc::mission_status_t* st, Ctx* c) {
        if (st->goal_id != c->id) return;
        c->acknowledged = true;
        if (c->first_utime < 0) c->first_utime = st->utime;
        c->last = *st;
        if (st->state == c->state && st->message == c->message) return;
        c->state = st->state, c->message = st->message;
        std::printf("mission: %s: %s\n", mission_state_name(st->state), st->message.c_str());
        std::fflush(stdout);
      },
      &ctx);
  mc::mission_goal_t m{};
  m.utime = std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
                .count();
  m.goal_id = ctx.id = m.utime / 1000000;
  m.goal.position[0] = g[0], m.goal.position[1] = g[1], m.goal.position[2] = g[2];
  m.goal.orientation[0] = std::cos(0.5 * g[3]), m.goal.orientation[3] = std::sin(0.5 * g[3]);
  m.seed = seed;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  auto left = [&] { return std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count(); };
  for (int k = 0; !ctx.acknowledged && left() > 0 && k < 60; ++k) {
    lcm.publish(mc::channels::MISSION_GOAL, &m);
    for (int j = 0; j < 10 && !ctx.acknowledged; ++j) lcm.handleTimeout(50);
  }
  if (!ctx.acknowledged) {
    std::printf("go: the mission did not take the goal (is it running? scripts/mc up e2e)\n");
    return 1;
  }
  using S = mc::mission_status_t;
  while (left() > 0 && ctx.state != S::REACHED && ctx.state != S::FAILED) lcm.handleTimeout(100);
  const mc::mission_status_t& st = ctx.last;
  std::printf(
      "go: %s after %d segments, %d steps, %.1f s of state time; %.3f m from the goal; first lift %.2f s after the "
      "goal; last footstep plan %.3f s, last contact plan %.2f s\n",
      mission_state_name(st.state), st.segment, st.steps_taken, static_cast<double>(st.utime - ctx.first_utime) * 1e-6,
      st.distance_to_goal, st.first_lift_latency, st.last_step_plan_time, st.last_contact_plan_time);
  if (ctx.state != S::REACHED && ctx.state != S::FAILED) std::printf("go: no outcome within %.0f s\n", timeout);
  return ctx.state == S::REACHED ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) return usage();
  const std::string cmd = argv[1];
  if (cmd == "--help" || cmd == "-h" || cmd == "help") return usage(stdout);
  if (cmd == "status") return status(argc, argv);
  if (cmd == "logdump" && argc == 3) return logdump(argv[2]);
  if (cmd == "plan") return plan(argc, argv);
  if (cmd == "go") return go(argc, argv);
  if (cmd == "reset") return reset(argc, argv);
  return usage();
}
