#include "mc/runtime/service.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

namespace mc::rt {
namespace {

// SIGINT/SIGTERM wake the poll() of spin_once through a self-pipe.
std::atomic<bool> g_signalled{false};
int g_signal_pipe[2] = {-1, -1};

void on_signal(int) {
  g_signalled = true;
  if (g_signal_pipe[1] >= 0) {
    const char byte = 1;
    [[maybe_unused]] ssize_t n = write(g_signal_pipe[1], &byte, 1);
  }
}

void install_signal_handlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  if (pipe(g_signal_pipe) == 0) {
    for (int fd : g_signal_pipe) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  }
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

std::string host_name() {
  char buf[256] = {};
  gethostname(buf, sizeof(buf) - 1);
  return buf;
}

std::string usage(const ServiceInfo& info) {
  return "usage: " + info.default_name +
         " [--lcm-url URL] [--config FILE.yaml] [--name NAME] [--help]\n"
         "  " +
         info.description + "\n";
}

constexpr auto kMinStatusInterval = std::chrono::milliseconds(50);  // at most 20 immediate reports/s
// Messages LCM holds per subscription until the handler runs; LCM's default of 30 is 30 ms of a
// 1 kHz stream, less than one lockstep burst of 34 ticks (a 30 Hz camera frame of states):
// beyond it LCM drops silently. 1000 holds a second of 1 kHz states.
constexpr int kSubscriptionQueue = 1000;
constexpr size_t kMaxNameLength = 64;  // of an instance name (--name)

}  // namespace

int64_t wall_utime() {
  return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

ServiceOptions parse_options(const ServiceInfo& info, int argc, char** argv, bool& help) {
  ServiceOptions o;
  o.name = info.default_name;
  help = false;
  for (int i = 1; i < argc; ++i) {
    std::string arg = argv[i];
    std::string value;
    bool has_value = false;
    if (const auto eq = arg.find('='); arg.rfind("--", 0) == 0 && eq != std::string::npos) {
      value = arg.substr(eq + 1), arg = arg.substr(0, eq), has_value = true;
    }
    auto take = [&]() {
      if (has_value) return value;
      if (i + 1 >= argc) throw std::invalid_argument(arg + " needs a value");
      return std::string(argv[++i]);
    };
    if (arg == "--help" || arg == "-h") {
      help = true;
    } else if (arg == "--lcm-url") {
      o.lcm_url = take();
    } else if (arg == "--config") {
      o.config_file = take();
    } else if (arg == "--name") {
      o.name = take();
      if (o.name.empty()) throw std::invalid_argument("--name must not be empty");
      // it goes into every heartbeat: a name that does not fit one hides the service
      if (o.name.size() > kMaxNameLength)
        throw std::invalid_argument("--name: at most " + std::to_string(kMaxNameLength) + " characters (got " +
                                    std::to_string(o.name.size()) + ")");
    } else {
      throw std::invalid_argument("unknown argument '" + arg + "'");
    }
  }
  return o;
}

Service::Service(ServiceOptions options, Config config)
    : options_(std::move(options)), config_(std::move(config)), log_(options_.name) {
  install_signal_handlers();
  lcm_ = std::make_unique<lcm::LCM>(options_.lcm_url);
  if (!lcm_->good()) {
    throw std::runtime_error("cannot open LCM" + (options_.lcm_url.empty() ? "" : " at '" + options_.lcm_url + "'") +
                             " (for UDP multicast: has `scripts/mc setup` added the multicast route?)");
  }
  every(1.0, [this] { publish_status(false); });
  status_pending_ = true;  // announce ourselves at once
}

Service::~Service() = default;

bool Service::stopping() const {
  return stop_requested_ || g_signalled;
}

void Service::add_subscription(const std::string& channel, std::unique_ptr<Subscription> sub) {
  Subscription* raw = sub.get();
  subscriptions_.push_back(std::move(sub));
  if (listening_)
    listen_to(channel, raw);
  else
    unheard_.emplace_back(channel, raw);
}

void Service::listen_to(const std::string& channel, Subscription* sub) {
  lcm::Subscription* lcm_sub = lcm_->subscribeFunction<Subscription*>(
      channel,
      [](const lcm::ReceiveBuffer* rbuf, const std::string& ch, Subscription* s) {
        s->on_raw(rbuf->data, rbuf->data_size, Received{ch, rbuf->recv_utime, rbuf->data_size});
      },
      sub);
  if (lcm_sub) lcm_sub->setQueueCapacity(kSubscriptionQueue);
}

void Service::listen() {
  if (listening_) return;
  listening_ = true;
  for (const auto& [channel, sub] : unheard_) listen_to(channel, sub);
  unheard_.clear();
  // What LCM received while it set up its socket, before this heartbeat, is dropped unheard: a
  // log shows it before the heartbeat (a robot model 1 ms before one was heard, and the replay,
  // which does not feed it, waited on every input)
  discarding_ = true;
  for (int n = 0; n < kDiscardLimit && lcm_->handleTimeout(0) > 0; ++n) {
  }
  discarding_ = false;
  last_immediate_status_ = {};
  publish_status(true);
}

void Service::deliver(const std::string& channel, const void* data, size_t size, int64_t receive_utime) {
  auto it = local_.find(channel);
  if (it == local_.end()) return;
  for (auto& sub : it->second) sub->on_raw(data, size, Received{channel, receive_utime, size});
}

void Service::reject(const std::string& channel, const std::string& reason) {
  ++counters_.rejected;
  const std::string text = "rejected a message on " + channel + ": " + reason;
  log_.warn(text);
  set_state(State::kDegraded, text);
}

void Service::set_state(State state, const std::string& message) {
  if (state == State::kError) log_.error(message);
  state_ = state;
  status_message_ = message;
  // Reports that arrive faster than the status rate limit are joined, not lost.
  if (!status_pending_ || unsent_.empty())
    unsent_ = message;
  else if (unsent_.size() < 4096)
    unsent_ += "; " + message;
  status_pending_ = true;
  publish_status(true);
}

void Service::report(const std::string& message) {
  log_.warn(message);
  set_state(std::max(state_, State::kDegraded), message);
}

void Service::publish_status(bool immediate) {
  const auto now = Clock::now();
  if (!listening_ && state_ < State::kError) return;                           // sent by the first spin
  if (immediate && now - last_immediate_status_ < kMinStatusInterval) return;  // sent by a later spin
  mc::service_status_t s;
  s.utime = wall_utime();
  s.name = options_.name;
  s.pid = static_cast<int32_t>(getpid());
  s.host = host_name();
  s.state = static_cast<int8_t>(state_);
  s.message = (status_pending_ && !unsent_.empty() ? unsent_ : status_message_).substr(0, 4096);
  s.uptime = std::chrono::duration<double>(now - started_).count();
  s.messages_received = counters_.received;
  s.messages_published = counters_.published;
  s.messages_rejected = counters_.rejected;
  std::vector<uint8_t> buf(static_cast<size_t>(s.getEncodedSize()));
  s.encode(buf.data(), 0, static_cast<int>(buf.size()));
  lcm_->publish(mc::channels::MC_STATUS, buf.data(), static_cast<unsigned>(buf.size()));
  last_immediate_status_ = now;
  status_pending_ = false;
  unsent_.clear();
}

bool Service::publish_raw(const std::string& channel, const void* data, size_t size) {
  listen();  // what it publishes may be answered at once (bullet_sim's first state in lockstep)
  if (lcm_->publish(channel, data, static_cast<unsigned>(size)) != 0) {
    set_state(State::kError, "LCM failed to publish on " + channel + " (" + std::to_string(size) + " bytes)");
    return false;
  }
  ++counters_.published;
  return true;
}

void Service::every(double period_s, std::function<void()> fn) {
  if (!(period_s > 0)) throw std::invalid_argument("timer period must be positive");
  const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(period_s));
  timers_.push_back({period, Clock::now() + period, std::move(fn)});
}

void Service::run_due_timers() {
  const auto now = Clock::now();
  for (size_t i = 0; i < timers_.size(); ++i) {
    if (timers_[i].next > now) continue;
    // Keep the phase; skip missed periods instead of firing a burst.
    do timers_[i].next += timers_[i].period;
    while (timers_[i].next <= now);
    try {
      timers_[i].fn();                   // may add timers: index, not iterator
    } catch (const std::exception& e) {  // a failing timer is reported, never the end of the service
      set_state(State::kError, std::string("timer failed: ") + e.what());
    }
  }
  if (status_pending_ && now - last_immediate_status_ >= kMinStatusInterval) publish_status(true);
}

bool Service::spin_once(double timeout_s) {
  if (stopping()) return false;
  listen();
  auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  for (const auto& t : timers_) deadline = std::min(deadline, t.next);
  if (status_pending_) deadline = std::min(deadline, last_immediate_status_ + kMinStatusInterval);

  const int64_t wait_ns =
      std::max<int64_t>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - Clock::now()).count());
  const timespec wait{static_cast<time_t>(wait_ns / 1000000000), static_cast<long>(wait_ns % 1000000000)};
  pollfd fds[2] = {{lcm_->getFileno(), POLLIN, 0}, {g_signal_pipe[0], POLLIN, 0}};
  const int n = ppoll(fds, g_signal_pipe[0] >= 0 ? 2 : 1, &wait, nullptr);
  if (n > 0 && (fds[0].revents & POLLIN)) {
    // Drain what has arrived, but never starve the timers.
    for (int i = 0; i < 64; ++i) {
      if (lcm_->handle() != 0) break;
      pollfd again{lcm_->getFileno(), POLLIN, 0};
      if (poll(&again, 1, 0) <= 0) break;
    }
  }
  run_due_timers();
  return !stopping();
}

bool Service::spin_until(const std::function<bool()>& pred, double timeout_s) {
  const auto end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (!pred()) {
    const double left = std::chrono::duration<double>(end - Clock::now()).count();
    if (left <= 0 || !spin_once(left)) break;
  }
  return pred();
}

int Service::run() {
  log_.info("running" + (options_.lcm_url.empty() ? "" : " on " + options_.lcm_url));
  while (spin_once(1.0)) {
  }
  log_.info("stopping");
  state_ = State::kStopping;
  status_message_ = "stopping";
  last_immediate_status_ = {};
  publish_status(true);
  return 0;
}

int run_service(const ServiceInfo& info, const ConfigSchema& schema, int argc, char** argv,
                const std::function<int(Service&)>& body) {
  bool help = false;
  ServiceOptions options;
  try {
    options = parse_options(info, argc, argv, help);
  } catch (const std::invalid_argument& e) {
    std::cerr << info.default_name << ": " << e.what() << "\n" << usage(info);
    return 2;
  }
  if (help) {
    std::cout << usage(info) << "config keys:\n" << schema.describe();
    return 0;
  }
  Logger log(options.name);
  Config config;
  try {
    config = options.config_file.empty() ? Config(schema) : load_config(schema, options.config_file);
  } catch (const ConfigError& e) {
    // Said once, on stderr and on MC_STATUS (so that `mc status` shows why the service is not
    // running): set_state logs what it reports.
    try {
      Service reporter(options, Config(schema));
      reporter.set_state(Service::State::kError, e.what());
    } catch (const std::exception&) {
      log.error(e.what());
    }
    return 1;
  }
  std::unique_ptr<Service> svc;
  try {
    svc = std::make_unique<Service>(options, std::move(config));
  } catch (const std::exception& e) {
    log.error(e.what());
    return 1;
  }
  try {
    return body(*svc);
  } catch (const std::exception& e) {
    svc->set_state(Service::State::kError, e.what());
    return 1;
  }
}

}  // namespace mc::rt
