// The service runtime: what every executable of the pipeline shares.
//
//   int main(int argc, char** argv) {
//     mc::rt::ConfigSchema schema;
//     schema.add("rate", 1.0, "publication rate [Hz]", 0.01, 1000.0);
//     return mc::rt::run_service({"model_publisher", "Republishes the robot model."}, schema, argc, argv,
//                                [](mc::rt::Service& svc) { ...; return svc.run(); });
//   }
//
// run_service() parses the common flags (--lcm-url, --config, --name, --help), loads the
// config, connects to LCM and calls the body. The Service then
//  - checks every received message before the handler sees it (wire format, fingerprint,
//    sizes, finite numbers, ranges, plus a per-subscription check such as known joint names);
//    a message that fails is counted, reported on MC_STATUS with channel and reason, and dropped;
//  - validates every message it publishes the same way and refuses to send garbage;
//  - publishes a heartbeat on MC_STATUS at 1 Hz, and at once on any error;
//  - runs timers, keeps latest messages, waits with timeouts, and stops cleanly on SIGINT/SIGTERM.
#pragma once

#include <lcm/lcm-cpp.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mc/channels.hpp"
#include "mc/msg_check.hpp"
#include "mc/runtime/config.hpp"
#include "mc/runtime/log.hpp"
#include "mc/service_status_t.hpp"

namespace mc::rt {

using Clock = std::chrono::steady_clock;

// Wall-clock time in microseconds since the epoch (the utime of messages from live sources).
int64_t wall_utime();

struct ServiceInfo {
  std::string default_name;  // --name overrides it
  std::string description;   // one line for --help
};

// The common command line.
struct ServiceOptions {
  std::string name;
  std::string lcm_url;      // empty: $LCM_DEFAULT_URL, else LCM's default
  std::string config_file;  // empty: schema defaults
};

// Metadata of a received, checked message.
struct Received {
  std::string channel;
  int64_t receive_utime = 0;  // wall clock at reception
  size_t bytes = 0;
};

// The latest valid message of a channel (see Service::keep_latest).
template <class T>
class Latest {
 public:
  bool has() const { return has_; }
  const T& get() const { return msg_; }
  // Seconds since it was received; infinity when nothing was.
  double age() const {
    return has_ ? std::chrono::duration<double>(Clock::now() - stamp_).count()
                : std::numeric_limits<double>::infinity();
  }
  uint64_t count() const { return count_; }

 private:
  friend class Service;
  T msg_{};
  bool has_ = false;
  Clock::time_point stamp_{};
  uint64_t count_ = 0;
};

class Service {
 public:
  enum class State : int8_t { kOk = 0, kDegraded = 1, kError = 2, kStopping = 3 };

  // Extra check of a decoded message: an empty string when fine, else the reason.
  template <class T>
  using Check = std::function<std::string(const T&)>;
  template <class T>
  using Handler = std::function<void(const T&, const Received&)>;

  Service(ServiceOptions options, Config config);
  ~Service();
  Service(const Service&) = delete;
  Service& operator=(const Service&) = delete;

  const std::string& name() const { return options_.name; }
  const Config& config() const { return config_; }
  const Logger& log() const { return log_; }
  lcm::LCM& lcm() { return *lcm_; }

  // Calls `handler` with each message on `channel` that decodes and passes the checks.
  template <class T>
  void subscribe(const std::string& channel, Handler<T> handler, Check<T> check = nullptr);

  // Like subscribe(), for messages given to deliver() only: nothing on `channel` is heard from
  // the bus (a log player inside the process feeds them).
  template <class T>
  void handle(const std::string& channel, Handler<T> handler, Check<T> check = nullptr);
  // Hands an encoded message to the handle() handlers of `channel`, through the same checks as
  // a message from the bus (a malformed one is rejected and reported).
  void deliver(const std::string& channel, const void* data, size_t size, int64_t receive_utime);

  // Keeps only the latest valid message of `channel`; the reference lives as long as the service.
  template <class T>
  const Latest<T>& keep_latest(const std::string& channel, Check<T> check = nullptr);

  // Publishes `msg` after validating it; an invalid message is not sent but reported. Returns
  // whether it was sent.
  template <class T>
  bool publish(const std::string& channel, const T& msg);

  // Runs `fn` every `period_s` seconds of wall time, the first time one period from now.
  void every(double period_s, std::function<void()> fn);

  // Subscribes to the channels given so far and publishes the first heartbeat, before any
  // message is handled; the first spin or publish does it otherwise (what a service publishes may
  // be answered at once). What a log holds before a service's first heartbeat, the service never
  // heard (a replay starts feeding there); until then only errors reach MC_STATUS. Later
  // subscriptions listen at once.
  void listen();
  // Handles messages and due timers for at most `timeout_s` seconds (returns early after
  // the first batch of messages). Returns false once shutdown was requested.
  bool spin_once(double timeout_s);
  // Handles messages until `pred()` holds or `timeout_s` passes; returns pred().
  bool spin_until(const std::function<bool()>& pred, double timeout_s);
  // Serves until SIGINT/SIGTERM or stop(); returns the process exit code.
  int run();
  void stop() { stop_requested_ = true; }
  bool stopping() const;

  // Health as shown on MC_STATUS. An error or a state change is published at once.
  void set_state(State state, const std::string& message);
  // Reports a problem (State::kDegraded) without changing what the service does.
  void report(const std::string& message);
  State state() const { return state_; }

  struct Counters {
    int64_t received = 0, published = 0, rejected = 0;
  };
  const Counters& counters() const { return counters_; }

 private:
  struct Subscription {
    virtual ~Subscription() = default;
    virtual void on_raw(const void* data, size_t size, const Received& meta) = 0;
  };
  template <class T>
  struct TypedSubscription;
  struct Timer {
    Clock::duration period;
    Clock::time_point next;
    std::function<void()> fn;
  };

  void add_subscription(const std::string& channel, std::unique_ptr<Subscription> sub);
  void listen_to(const std::string& channel, Subscription* sub);
  void reject(const std::string& channel, const std::string& reason);
  void publish_status(bool immediate);
  bool publish_raw(const std::string& channel, const void* data, size_t size);
  void run_due_timers();

  ServiceOptions options_;
  Config config_;
  Logger log_;
  std::unique_ptr<lcm::LCM> lcm_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::vector<std::pair<std::string, Subscription*>> unheard_;  // subscribed before the first spin
  bool listening_ = false;                                      // the first spin has subscribed them
  bool discarding_ = false;                                     // listen() drops what came before it
  static constexpr int kDiscardLimit = 100000;
  std::map<std::string, std::vector<std::unique_ptr<Subscription>>> local_;  // handle()
  std::vector<std::shared_ptr<void>> latest_holders_;
  std::vector<Timer> timers_;
  Counters counters_;
  State state_ = State::kOk;
  std::string status_message_ = "started";
  std::string unsent_;  // reports not yet published (rate limit)
  Clock::time_point started_ = Clock::now();
  Clock::time_point last_immediate_status_{};
  bool status_pending_ = false;
  bool stop_requested_ = false;
  std::vector<uint8_t> encode_buffer_;
};

// Parses flags, loads the config and runs `body` inside a Service. Flag errors print usage and
// return 2; config or start-up errors are logged (and reported on MC_STATUS when LCM is up)
// and return 1; an exception escaping `body` is reported the same way.
int run_service(const ServiceInfo& info, const ConfigSchema& schema, int argc, char** argv,
                const std::function<int(Service&)>& body);

// Exposed for tests: parse the common flags. Throws std::invalid_argument on bad flags; sets
// `help` when --help was given.
ServiceOptions parse_options(const ServiceInfo& info, int argc, char** argv, bool& help);

// ------------------------------------------------------------------ implementation details

template <class T>
struct Service::TypedSubscription : Service::Subscription {
  Service* svc;
  Handler<T> handler;
  Check<T> check;
  T msg;
  TypedSubscription(Service* s, Handler<T> h, Check<T> c) : svc(s), handler(std::move(h)), check(std::move(c)) {}

  void on_raw(const void* data, size_t size, const Received& meta) override {
    if (svc->discarding_) return;  // it came before the service listened
    std::string err;
    if (!mc::msg::wire_check(mc::msg::Tag<T>{}, data, size, err)) return svc->reject(meta.channel, "malformed: " + err);
    try {
      // A fresh object for every message: lcm-gen 1.3.1 does not resize an array whose new
      // length is 0, so decoding into the last message would keep its elements.
      msg = T{};
      if (msg.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size))
        return svc->reject(meta.channel, "malformed: LCM decode failed");
    } catch (const std::exception& e) {
      return svc->reject(meta.channel, std::string("malformed: ") + e.what());
    }
    if (!mc::msg::validate(msg, err)) return svc->reject(meta.channel, "invalid: " + err);
    if (check) {
      err = check(msg);
      if (!err.empty()) return svc->reject(meta.channel, "invalid: " + err);
    }
    ++svc->counters_.received;
    try {
      handler(msg, meta);
    } catch (const std::exception& e) {
      svc->set_state(State::kError, "handler of " + meta.channel + " failed: " + e.what());
    }
  }
};

template <class T>
void Service::subscribe(const std::string& channel, Handler<T> handler, Check<T> check) {
  add_subscription(channel, std::make_unique<TypedSubscription<T>>(this, std::move(handler), std::move(check)));
}

template <class T>
void Service::handle(const std::string& channel, Handler<T> handler, Check<T> check) {
  local_[channel].push_back(std::make_unique<TypedSubscription<T>>(this, std::move(handler), std::move(check)));
}

template <class T>
const Latest<T>& Service::keep_latest(const std::string& channel, Check<T> check) {
  auto holder = std::make_shared<Latest<T>>();
  Latest<T>* latest = holder.get();
  latest_holders_.push_back(holder);
  subscribe<T>(
      channel,
      [latest](const T& m, const Received&) {
        latest->msg_ = m;
        latest->has_ = true;
        latest->stamp_ = Clock::now();
        ++latest->count_;
      },
      std::move(check));
  return *latest;
}

template <class T>
bool Service::publish(const std::string& channel, const T& msg) {
  std::string err;
  if (!mc::msg::validate(msg, err)) {
    set_state(State::kError, "refused to publish an invalid message on " + channel + ": " + err);
    return false;
  }
  const int size = msg.getEncodedSize();
  if (encode_buffer_.size() < static_cast<size_t>(size)) encode_buffer_.resize(size);
  if (msg.encode(encode_buffer_.data(), 0, size) != size) {
    set_state(State::kError, "failed to encode a message for " + channel);
    return false;
  }
  return publish_raw(channel, encode_buffer_.data(), static_cast<size_t>(size));
}

}  // namespace mc::rt
