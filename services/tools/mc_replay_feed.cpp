// mc_replay_feed: feeds one live service the inputs of a recorded log on the log's clock and
// records what it publishes (scripts/mc replay LOG --only SERVICE --check).
//
//   mc_replay_feed --log LOG --service NAME --inputs REGEX --outputs REGEX --out OUT
//                  [--lcm-url URL] [--timeout S] [--ready-timeout S] [--gap US] [--stall S]
//
// The feed starts at the service's first heartbeat in the log (what it received before it was
// up, it never saw). Before each input it waits until the live service has published as many
// outputs as the recording holds up to that input, so a service answering every message in
// turn (whole_body_ctrl) sees the same interleaving as in the recording, and one answering
// later from a worker (contact_planner) is waited for (--stall seconds without an answer and it goes
// on: see below); no wall-clock pacing, only a gap of --gap
// microseconds between inputs (default 100) so that a service's subscription queue is not
// overrun by a burst (LCM drops what overflows it). Every output is
// written to OUT as an LCM log. Exit 0 when every expected output came, 3 when one did not
// within --timeout (the comparison then shows where), 2 on bad arguments.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <regex>
#include <string>
#include <vector>

#include <sys/select.h>

#include "mc/channels.hpp"
#include "mc/service_status_t.hpp"

namespace {

struct Args {
  std::string log, service, inputs, outputs, out, url, stalls_out;
  double timeout = 60, ready_timeout = 20, stall = 5;
  int gap_us = 100;
};

int usage() {
  std::fprintf(
      stderr,
      "usage: mc_replay_feed --log LOG --service NAME --inputs REGEX --outputs REGEX --out OUT\n"
      "                      [--lcm-url URL] [--timeout S] [--ready-timeout S] [--gap US] [--stall S]\n"
      "                      [--stalls-out FILE]   (the utime of each input it went on without an answer to)\n");
  return 2;
}

struct Feed {
  lcm::LCM lcm;
  lcm::LogFile out;
  std::string service;
  int64_t received = 0;
  int64_t log_time = 0;  // the log time of the latest input fed: the outputs' event time
  bool ready = false;

  Feed(const std::string& url, const std::string& out_path) : lcm(url), out(out_path, "w") {}

  void on_output(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
    lcm::LogEvent e{};
    e.eventnum = received;
    e.timestamp = log_time;
    e.channel = channel;
    e.datalen = static_cast<int32_t>(rbuf->data_size);
    e.data = rbuf->data;
    out.writeEvent(&e);
    ++received;
  }
  void on_status(const lcm::ReceiveBuffer*, const std::string&, const mc::service_status_t* s) {
    ready |= s->name == service;
  }
  // Handles messages until `done` or `seconds` of wall time pass; returns done().
  template <class Done>
  bool wait(Done done, double seconds) {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
    const int fd = lcm.getFileno();
    while (!done()) {
      const double left = std::chrono::duration<double>(until - std::chrono::steady_clock::now()).count();
      if (left <= 0) return false;
      const long us = static_cast<long>(std::min(left, 0.1) * 1e6) + 1;
      timeval tv{us / 1000000, us % 1000000};
      fd_set fds;
      FD_ZERO(&fds);
      FD_SET(fd, &fds);
      if (select(fd + 1, &fds, nullptr, nullptr, &tv) > 0) lcm.handle();
    }
    return true;
  }
};

bool is_heartbeat_of(const lcm::LogEvent& e, const std::string& service) {
  if (e.channel != mc::channels::MC_STATUS) return false;
  mc::service_status_t s;
  return s.decode(e.data, 0, e.datalen) >= 0 && s.name == service;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  a.url = std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL") : "";
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    if (k == "--help" || k == "-h") return usage(), 0;
    if (i + 1 >= argc) return usage();
    const std::string v = argv[++i];
    if (k == "--log")
      a.log = v;
    else if (k == "--service")
      a.service = v;
    else if (k == "--inputs")
      a.inputs = v;
    else if (k == "--outputs")
      a.outputs = v;
    else if (k == "--out")
      a.out = v;
    else if (k == "--lcm-url")
      a.url = v;
    else if (k == "--timeout")
      a.timeout = std::atof(v.c_str());
    else if (k == "--ready-timeout")
      a.ready_timeout = std::atof(v.c_str());
    else if (k == "--gap")
      a.gap_us = std::atoi(v.c_str());
    else if (k == "--stall")
      a.stall = std::atof(v.c_str());
    else if (k == "--stalls-out")
      a.stalls_out = v;
    else
      return std::fprintf(stderr, "mc_replay_feed: unknown option %s\n", k.c_str()), usage();
  }
  if (a.log.empty() || a.service.empty() || a.inputs.empty() || a.outputs.empty() || a.out.empty()) return usage();
  if (!(a.timeout > 0) || !(a.ready_timeout > 0))
    return std::fprintf(stderr, "mc_replay_feed: timeouts must be > 0\n"), 2;
  std::regex inputs, outputs;
  try {
    inputs = std::regex(a.inputs), outputs = std::regex(a.outputs);
  } catch (const std::regex_error& e) {
    return std::fprintf(stderr, "mc_replay_feed: bad channel regex: %s\n", e.what()), 2;
  }
  lcm::LogFile log(a.log, "r");
  if (!log.good()) return std::fprintf(stderr, "mc_replay_feed: cannot read %s\n", a.log.c_str()), 2;
  Feed feed(a.url, a.out);
  if (!feed.lcm.good()) return std::fprintf(stderr, "mc_replay_feed: LCM is not available at %s\n", a.url.c_str()), 2;
  if (!feed.out.good()) return std::fprintf(stderr, "mc_replay_feed: cannot write %s\n", a.out.c_str()), 2;
  feed.service = a.service;
  feed.lcm.subscribe(a.outputs, &Feed::on_output, &feed)->setQueueCapacity(100000);
  feed.lcm.subscribe(mc::channels::MC_STATUS, &Feed::on_status, &feed);

  if (!feed.wait([&] { return feed.ready; }, a.ready_timeout)) {
    std::fprintf(stderr, "mc_replay_feed: no heartbeat of %s within %.0f s\n", a.service.c_str(), a.ready_timeout);
    return 3;
  }
  bool started = false;
  int64_t fed = 0, expected = 0, stalls = 0, deficit = 0;
  int64_t last_input_utime = -1;  // every message type starts with its utime, after the fingerprint
  std::vector<int64_t> unanswered;
  auto last_progress = std::chrono::steady_clock::now();
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    if (!started) {
      started = is_heartbeat_of(*e, a.service);
      continue;
    }
    if (std::regex_match(e->channel, outputs)) {
      ++expected;
      continue;
    }
    if (!std::regex_match(e->channel, inputs)) continue;
    // A service that stops publishing for --stall seconds while the log says it published more
    // either answers later (a planner's worker: its answer comes while the feed goes on) or lost
    // the input (lcm-logger dropped it in the recording): the feed goes on either way.
    int64_t seen = feed.received;
    const auto progress = [&] {
      if (feed.received != seen) seen = feed.received, last_progress = std::chrono::steady_clock::now();
      return feed.received + deficit >= expected ||
             std::chrono::duration<double>(std::chrono::steady_clock::now() - last_progress).count() > a.stall;
    };
    if (!feed.wait(progress, a.timeout)) {
      std::fprintf(stderr,
                   "mc_replay_feed: %s published %lld of the %lld outputs the log holds before its input %lld (%s at "
                   "log time %.6f s) within %.0f s\n",
                   a.service.c_str(), static_cast<long long>(feed.received), static_cast<long long>(expected),
                   static_cast<long long>(fed), e->channel.c_str(), e->timestamp * 1e-6, a.timeout);
      return 3;
    }
    if (feed.received + deficit < expected) {  // not waited for again
      ++stalls, deficit = expected - feed.received;
      unanswered.push_back(last_input_utime);
    }
    last_progress = std::chrono::steady_clock::now();
    feed.wait([] { return false; }, 1e-6 * a.gap_us);
    feed.log_time = e->timestamp;
    feed.lcm.publish(e->channel, e->data, static_cast<unsigned>(e->datalen));
    ++fed;
    if (e->datalen >= 16) {
      const auto* b = static_cast<const uint8_t*>(e->data) + 8;
      uint64_t u = 0;
      for (int k = 0; k < 8; ++k) u = (u << 8) | b[k];
      last_input_utime = static_cast<int64_t>(u);
    }
  }
  if (!started) {
    std::fprintf(stderr, "mc_replay_feed: the log holds no heartbeat of %s: it was not running\n", a.service.c_str());
    return 3;
  }
  const bool all = feed.wait([&] { return feed.received + deficit >= expected; }, a.timeout);
  if (!a.stalls_out.empty()) {
    std::FILE* f = std::fopen(a.stalls_out.c_str(), "w");
    if (!f) return std::fprintf(stderr, "mc_replay_feed: cannot write %s\n", a.stalls_out.c_str()), 3;
    for (int64_t u : unanswered) std::fprintf(f, "%lld\n", static_cast<long long>(u));
    std::fclose(f);
  }
  feed.wait([] { return false; }, 0.3);  // anything more it publishes counts against it
  std::printf("fed %lld inputs; %s published %lld outputs, the log holds %lld; went on without an answer %lld times\n",
              static_cast<long long>(fed), a.service.c_str(), static_cast<long long>(feed.received),
              static_cast<long long>(expected), static_cast<long long>(stalls));
  return all ? 0 : 3;
}
