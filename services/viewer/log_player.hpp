// A recorded LCM log played inside the viewer (`scripts/mc view LOG`): nothing goes on the bus.
// The log is indexed once (its events' times and file offsets, read from the headers of LCM's
// log format); playing hands the events due at the playback time to a callback, in log order;
// seeking first hands over the latest event before the new time of each channel in
// `layer_channels` (the map, the model, a plan: what was on screen at that moment), then plays on
// from there.
#pragma once

#include <cstdint>
#include <functional>
#include <set>
#include <string>
#include <vector>

struct _lcm_eventlog_t;

namespace mc::viewer {

class LogPlayer {
 public:
  using Event = std::function<void(const std::string& channel, const void* data, size_t size, int64_t utime)>;
  // Plays the events of the `wanted` channels. Throws std::runtime_error naming the file and
  // what is wrong with it.
  LogPlayer(const std::string& path, const std::set<std::string>& wanted, const std::set<std::string>& layer_channels);
  ~LogPlayer();
  LogPlayer(const LogPlayer&) = delete;
  LogPlayer& operator=(const LogPlayer&) = delete;

  double duration() const;  // [s] from the first event to the last
  int64_t start_utime() const { return index_.front().utime; }
  size_t events() const { return index_.size(); }
  double time() const { return time_; }  // [s] since the first event
  bool playing() const { return playing_; }
  double speed() const { return speed_; }

  void play(double wall_s);
  void pause();
  void set_speed(double speed, double wall_s);
  // Moves to `t` [s] (clamped), handing the layer channels' latest events before it to `fn`.
  void seek(double t, double wall_s, const Event& fn);
  // While playing: every event up to the playback time at wall time `wall_s` to `fn` (at most
  // `max_events` per call, so that a long jump does not stall the caller).
  void poll(double wall_s, const Event& fn, size_t max_events = 20000);

 private:
  struct Entry {
    int64_t utime;
    int64_t offset;
    int32_t channel;  // index into channels_
  };
  void read(const Entry& e, const Event& fn);

  std::string path_;
  _lcm_eventlog_t* log_ = nullptr;
  std::vector<std::string> channels_;
  std::set<int32_t> layers_;
  std::vector<Entry> index_;
  size_t next_ = 0;  // the next event to play
  double time_ = 0, speed_ = 1;
  bool playing_ = false;
  double wall_at_ = 0, time_at_ = 0;  // playback time `time_at_` at wall time `wall_at_`
};

}  // namespace mc::viewer
