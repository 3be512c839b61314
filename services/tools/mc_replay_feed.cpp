// mc_replay_feed: feeds one live service the inputs of a recorded log on the log's clock and
// records what it publishes (scripts/mc replay LOG --only SERVICE --check).
//
//   mc_replay_feed --log LOG --service NAME --inputs REGEX --outputs REGEX --out OUT
//                  [--lcm-url URL] [--timeout S] [--ready-timeout S] [--gap US] [--stall S]
//                  [--speed X] [--stalls-out FILE] [--answered INPUT=OUTPUT]...
//
// The feed starts at the service's first heartbeat in the log (what it received before it was
// up, it never saw). Before each input it waits until the live service has published as many
// outputs as the recording holds up to that input, so a service answering every message in
// turn (whole_body_ctrl) sees the same interleaving as in the recording, and one answering
// later from a worker (contact_planner) is waited for (--stall seconds without an answer and it goes
// on: see below); no wall-clock pacing, only a gap of --gap
// microseconds between inputs (default 100) so that a service's subscription queue is not
// overrun by a burst (LCM drops what overflows it). --speed X paces the inputs as well: an input
// is fed no earlier than its log time divided by X after the first (lcm-logplayer's clock; 0, the
// default, is as fast as the service answers), so a check at several speeds shows that a
// service's outputs do not depend on the wall clock. --answered INPUT=OUTPUT names an input
// the service may drop unseen (surface_mapper's depth images: latest wins while it is busy, or
// lost on its bus): each OUTPUT answers the INPUT of its utime, and only the INPUTs the
// recording holds an answer to are fed, each once the service has answered the one before, so
// the replayed service processes exactly the frames the recorded one did. Every output is
// written to OUT as an LCM log. Exit 0 when every expected output came, 3 when one did not
// within --timeout (the comparison then shows where), 2 on bad arguments.
#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <map>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <sys/select.h>

#include "mc/channels.hpp"
#include "mc/service_status_t.hpp"

namespace {

struct Args {
  std::string log, service, inputs, outputs, out, url, stalls_out;
  std::map<std::string, std::string> answered;  // input channel -> the output channel answering it
  double timeout = 60, ready_timeout = 20, stall = 5, speed = 0;
  int gap_us = 100;
};

int usage() {
  std::fprintf(stderr,
               "usage: mc_replay_feed --log LOG --service NAME --inputs REGEX --outputs REGEX --out OUT\n"
               "                      [--lcm-url URL] [--timeout S] [--ready-timeout S] [--gap US] [--stall S]\n"
               "                      [--speed X]           (inputs paced at X times the log's clock; 0: unpaced)\n"
               "                      [--stalls-out FILE]   (the utime of each input it went on without an answer to)\n"
               "                      [--answered INPUT=OUTPUT]...  (only the INPUTs an OUTPUT of theirs answers)\n");
  return 2;
}

// Every message type starts with its utime, after the 8-byte fingerprint.
int64_t utime_of(const void* data, int64_t size) {
  if (size < 16) return -1;
  const auto* b = static_cast<const uint8_t*>(data) + 8;
  uint64_t u = 0;
  for (int k = 0; k < 8; ++k) u = (u << 8) | b[k];
  return static_cast<int64_t>(u);
}

// The answers an output channel holds in the recording (their utimes, in order), matched in
// order to the inputs they answer: an input is answered when it is the next answer's input (a
// service answers in turn). Answers to inputs the log lacks (lcm-logger lost them) are passed
// over; a new run of inputs (their times going back, a reset) passes over what is left of the
// last run's answers, and no match crosses into the next run's.
class AnswerMatch {
 public:
  explicit AnswerMatch(std::vector<int64_t> utimes) : a_(std::move(utimes)) {}
  bool answered(int64_t u) {
    if (previous_ >= 0 && u < previous_) {
      while (next_ < a_.size() && !run_start(next_)) ++next_;
      current_ = next_;
    }
    previous_ = u;
    auto in_run = [&](size_t i) { return i == current_ || !run_start(i); };
    while (next_ < a_.size() && a_[next_] < u && in_run(next_)) ++next_;
    if (next_ < a_.size() && a_[next_] == u && in_run(next_)) return ++next_, true;
    return false;
  }

 private:
  bool run_start(size_t i) const { return i > 0 && a_[i] < a_[i - 1]; }
  std::vector<int64_t> a_;
  size_t next_ = 0, current_ = 0;  // the first answer not matched yet; where the inputs' run starts
  int64_t previous_ = -1;          // the utime of the last input
};

struct Feed {
  lcm::LCM lcm;
  lcm::LogFile out;
  std::string service;
  int64_t received = 0;
  int64_t log_time = 0;  // the log time of the latest input fed: the outputs' event time
  bool ready = false;
  std::map<std::string, std::set<int64_t>> answers;  // the utimes each answering output channel published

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
    if (auto it = answers.find(channel); it != answers.end())
      it->second.insert(utime_of(rbuf->data, static_cast<int64_t>(rbuf->data_size)));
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
    else if (k == "--speed")
      a.speed = std::atof(v.c_str());
    else if (k == "--answered") {
      const size_t eq = v.find('=');
      if (eq == std::string::npos || eq == 0 || eq + 1 == v.size())
        return std::fprintf(stderr, "mc_replay_feed: --answered needs INPUT=OUTPUT, not '%s'\n", v.c_str()), 2;
      a.answered[v.substr(0, eq)] = v.substr(eq + 1);
    } else if (k == "--stalls-out")
      a.stalls_out = v;
    else
      return std::fprintf(stderr, "mc_replay_feed: unknown option %s\n", k.c_str()), usage();
  }
  if (a.log.empty() || a.service.empty() || a.inputs.empty() || a.outputs.empty() || a.out.empty()) return usage();
  if (!(a.timeout > 0) || !(a.ready_timeout > 0))
    return std::fprintf(stderr, "mc_replay_feed: timeouts must be > 0\n"), 2;
  if (!(a.speed >= 0)) return std::fprintf(stderr, "mc_replay_feed: --speed must be >= 0 (0: unpaced)\n"), 2;
  std::regex inputs, outputs;
  try {
    inputs = std::regex(a.inputs), outputs = std::regex(a.outputs);
  } catch (const std::regex_error& e) {
    return std::fprintf(stderr, "mc_replay_feed: bad channel regex: %s\n", e.what()), 2;
  }
  // The utimes of each answering output in the recording, in order (from the service's first
  // heartbeat on; a new run, a reset, starts its times again)
  std::map<std::string, std::vector<int64_t>> recorded_answers;
  if (!a.answered.empty()) {
    lcm::LogFile pre(a.log, "r");
    if (!pre.good()) return std::fprintf(stderr, "mc_replay_feed: cannot read %s\n", a.log.c_str()), 2;
    for (const auto& [in, out] : a.answered) recorded_answers[out];
    bool up = false;
    while (const lcm::LogEvent* e = pre.readNextEvent()) {
      up = up || is_heartbeat_of(*e, a.service);
      if (auto it = recorded_answers.find(e->channel); up && it != recorded_answers.end())
        it->second.push_back(utime_of(e->data, e->datalen));
    }
  }
  std::map<std::string, AnswerMatch> matches;  // per answering output
  for (auto& [out, utimes] : recorded_answers) matches.emplace(out, AnswerMatch(std::move(utimes)));
  lcm::LogFile log(a.log, "r");
  if (!log.good()) return std::fprintf(stderr, "mc_replay_feed: cannot read %s\n", a.log.c_str()), 2;
  Feed feed(a.url, a.out);
  if (!feed.lcm.good()) return std::fprintf(stderr, "mc_replay_feed: LCM is not available at %s\n", a.url.c_str()), 2;
  if (!feed.out.good()) return std::fprintf(stderr, "mc_replay_feed: cannot write %s\n", a.out.c_str()), 2;
  feed.service = a.service;
  for (const auto& [in, out] : a.answered) feed.answers[out];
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
  std::map<std::string, int64_t> skipped, pending;  // per answered input: unanswered ones left out, the last fed
  auto last_progress = std::chrono::steady_clock::now();
  auto wall_start = std::chrono::steady_clock::now();  // when the first input is fed
  int64_t first_log_time = -1, last_log_time = -1;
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
    const auto answered = a.answered.find(e->channel);
    if (answered != a.answered.end()) {
      if (!matches.at(answered->second).answered(utime_of(e->data, e->datalen))) {
        ++skipped[e->channel];  // the recorded service dropped it unseen, or never received it
        continue;
      }
      // the answer to the previous one first: a service dropping inputs while busy would drop this one
      if (auto p = pending.find(e->channel); p != pending.end()) {
        const std::set<int64_t>& got = feed.answers[answered->second];
        const auto since = std::chrono::steady_clock::now();
        feed.wait(
            [&] {
              return got.count(p->second) ||
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count() > a.stall;
            },
            a.timeout);
      }
      pending[e->channel] = utime_of(e->data, e->datalen);
    }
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
    if (first_log_time < 0) first_log_time = e->timestamp, wall_start = std::chrono::steady_clock::now();
    last_log_time = e->timestamp;
    if (a.speed > 0) {  // lcm-logplayer's pace: the log's time since the first input, over the speed
      const auto due =
          wall_start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                           std::chrono::duration<double>(1e-6 * (e->timestamp - first_log_time) / a.speed));
      const double ahead = std::chrono::duration<double>(due - std::chrono::steady_clock::now()).count();
      if (ahead > 0) feed.wait([] { return false; }, ahead);
      last_progress = std::chrono::steady_clock::now();  // a stall is counted from the input on
    }
    feed.log_time = e->timestamp;
    feed.lcm.publish(e->channel, e->data, static_cast<unsigned>(e->datalen));
    ++fed;
    if (e->datalen >= 16) last_input_utime = utime_of(e->data, e->datalen);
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
  const double log_seconds = first_log_time < 0 ? 0.0 : 1e-6 * static_cast<double>(last_log_time - first_log_time);
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  std::printf(
      "fed %lld inputs; %s published %lld outputs, the log holds %lld; went on without an answer %lld times\n"
      "fed %.3f s of log in %.3f s (%.2f log seconds per wall second)\n",
      static_cast<long long>(fed), a.service.c_str(), static_cast<long long>(feed.received),
      static_cast<long long>(expected), static_cast<long long>(stalls), log_seconds, wall_seconds,
      wall_seconds > 0 ? log_seconds / wall_seconds : 0.0);
  for (const auto& [channel, n] : skipped)
    std::printf("left out %lld %s the recorded service did not answer (dropped while busy, or never received)\n",
                static_cast<long long>(n), channel.c_str());
  return all ? 0 : 3;
}
