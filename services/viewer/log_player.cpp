#include "log_player.hpp"

#include <lcm/eventlog.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

namespace mc::viewer {

namespace {

// LCM's log format (lcm/eventlog.c): per event a big-endian header of the sync word 0xEDA1DA01,
// the event number (8 bytes), the timestamp [us] (8), the channel's length (4) and the data's
// length (4), then the channel and the data.
bool read_u32(std::FILE* f, uint32_t& v) {
  unsigned char b[4];
  if (std::fread(b, 1, 4, f) != 4) return false;
  v = (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | b[3];
  return true;
}
bool read_u64(std::FILE* f, uint64_t& v) {
  uint32_t hi, lo;
  if (!read_u32(f, hi) || !read_u32(f, lo)) return false;
  v = (uint64_t{hi} << 32) | lo;
  return true;
}

}  // namespace

LogPlayer::LogPlayer(const std::string& path, const std::set<std::string>& wanted,
                     const std::set<std::string>& layer_channels)
    : path_(path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw std::runtime_error("cannot read the log " + path);
  std::map<std::string, int32_t> ids;
  for (;;) {
    const int64_t offset = ftello(f);
    uint32_t sync, clen, dlen;
    uint64_t num, ts;
    if (!read_u32(f, sync)) break;  // the end
    if (sync != 0xEDA1DA01u || !read_u64(f, num) || !read_u64(f, ts) || !read_u32(f, clen) || !read_u32(f, dlen) ||
        clen > 4096) {
      if (index_.empty()) {
        std::fclose(f);
        throw std::runtime_error(path + " is not an LCM log (no event header at byte " + std::to_string(offset) + ")");
      }
      break;  // a truncated last event (the recorder stopped mid-write): play what is complete
    }
    std::string channel(clen, '\0');
    if (std::fread(&channel[0], 1, clen, f) != clen || fseeko(f, dlen, SEEK_CUR) != 0) break;
    if (!wanted.count(channel)) continue;
    auto [it, added] = ids.emplace(channel, static_cast<int32_t>(channels_.size()));
    if (added) channels_.push_back(channel);
    index_.push_back({static_cast<int64_t>(ts), offset, it->second});
  }
  std::fclose(f);
  if (index_.empty()) throw std::runtime_error(path + " holds no event on a channel the viewer shows");
  for (const std::string& c : layer_channels)
    if (ids.count(c)) layers_.insert(ids[c]);
  log_ = lcm_eventlog_create(path.c_str(), "r");
  if (!log_) throw std::runtime_error("cannot open the log " + path);
}

LogPlayer::~LogPlayer() {
  if (log_) lcm_eventlog_destroy(log_);
}

double LogPlayer::duration() const {
  return (index_.back().utime - index_.front().utime) * 1e-6;
}

void LogPlayer::play(double wall_s) {
  if (playing_) return;
  if (next_ >= index_.size()) {  // at the end: from the start again
    next_ = 0;
    time_ = 0;
  }
  playing_ = true;
  wall_at_ = wall_s;
  time_at_ = time_;
}

void LogPlayer::pause() {
  playing_ = false;
}

void LogPlayer::set_speed(double speed, double wall_s) {
  time_at_ = time_;
  wall_at_ = wall_s;
  speed_ = std::clamp(speed, 0.01, 100.0);
}

void LogPlayer::read(const Entry& e, const Event& fn) {
  if (fseeko(log_->f, e.offset, SEEK_SET) != 0) return;
  lcm_eventlog_event_t* ev = lcm_eventlog_read_next_event(log_);
  if (!ev) return;
  fn(ev->channel, ev->data, static_cast<size_t>(ev->datalen), ev->timestamp);
  lcm_eventlog_free_event(ev);
}

void LogPlayer::seek(double t, double wall_s, const Event& fn) {
  t = std::clamp(t, 0.0, duration());
  const int64_t target = index_.front().utime + static_cast<int64_t>(t * 1e6);
  next_ = static_cast<size_t>(
      std::lower_bound(index_.begin(), index_.end(), target, [](const Entry& e, int64_t u) { return e.utime < u; }) -
      index_.begin());
  // The latest event before `t` of each layer channel, in log order.
  std::vector<size_t> latest;
  std::set<int32_t> found;
  for (size_t i = next_; i-- > 0 && found.size() < layers_.size();) {
    const int32_t c = index_[i].channel;
    if (layers_.count(c) && found.insert(c).second) latest.push_back(i);
  }
  std::sort(latest.begin(), latest.end());
  for (size_t i : latest) read(index_[i], fn);
  if (next_ > 0) read(index_[next_ - 1], fn);  // and the event just before: the robot's state there
  time_ = time_at_ = t;
  wall_at_ = wall_s;
}

void LogPlayer::poll(double wall_s, const Event& fn, size_t max_events) {
  if (!playing_) return;
  const double t = std::min(duration(), time_at_ + (wall_s - wall_at_) * speed_);
  const int64_t until = index_.front().utime + static_cast<int64_t>(t * 1e6);
  for (size_t n = 0; next_ < index_.size() && index_[next_].utime <= until && n < max_events; ++n)
    read(index_[next_++], fn);
  time_ = next_ < index_.size() ? t : duration();
  if (next_ >= index_.size()) playing_ = false;
}

}  // namespace mc::viewer
