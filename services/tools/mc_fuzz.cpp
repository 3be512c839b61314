// mc_fuzz: seeded hostile input for the services, over the real bus. On every channel of
// config/channels.yaml (or those given) it publishes messages of the channel's type built by
// the generated filler, then mutated: valid, empty, bit flips, truncated, extended, extreme
// values written over the payload (1e308, NaN, inf, 5.4e28, INT32_MAX, -1), random bytes after
// the right fingerprint, another type's message. And LCM's fragment layer itself: a large
// message sent as raw UDP fragments with one missing, one duplicated, all reordered, a wrong
// fragment count, an offset past the end, a size that does not match. Paced (--rate) so that
// what the services see is the content, not socket overflow. Prints what it sent.
//
//   mc_fuzz [--lcm-url URL] [--seed N] [--messages N] [--rate HZ] [--channels A,B,...]
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>
#include <lcm/lcm-cpp.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "mc/channels.hpp"
#include "mc/depth_image_t.hpp"
#include "mc/msg_testing.hpp"

namespace {

using Bytes = std::vector<uint8_t>;

const char* kKinds[] = {"valid", "empty", "bit_flips", "truncated", "extended", "extremes", "garbage", "other_type"};
constexpr int kNumKinds = 8;

template <class T>
Bytes encode(const T& m) {
  Bytes b(static_cast<size_t>(m.getEncodedSize()));
  m.encode(b.data(), 0, static_cast<int>(b.size()));
  return b;
}

// A message of `channel`'s type with the filler's contents.
Bytes message(const std::string& channel, uint64_t seed, mc::msg::Filler::Size size) {
  Bytes out;
  mc::channels::with_channel_type(channel, [&](auto tag) {
    using T = typename decltype(tag)::type;
    T m{};
    mc::msg::Filler f(seed, size);
    mc::msg::fill(m, f);
    out = encode(m);
  });
  return out;
}

void put_double(Bytes& b, size_t at, double v) {
  uint64_t u;
  std::memcpy(&u, &v, 8);
  for (int i = 7; i >= 0; --i) b[at + static_cast<size_t>(7 - i)] = static_cast<uint8_t>(u >> (8 * i));  // big endian
}

Bytes mutate(const std::string& channel, int kind, std::mt19937_64& rng) {
  const uint64_t seed = rng();
  auto pick = [&](size_t n) { return static_cast<size_t>(rng() % std::max<size_t>(n, 1)); };
  Bytes b = message(channel, seed, kind == 1 ? mc::msg::Filler::Size::kEmpty : mc::msg::Filler::Size::kRandom);
  switch (kind) {
    case 0:
    case 1: break;
    case 2:
      for (int i = 0, n = 1 + static_cast<int>(rng() % 16); i < n && !b.empty(); ++i)
        b[pick(b.size())] ^= static_cast<uint8_t>(1u << (rng() % 8));
      break;
    case 3: b.resize(pick(b.size())); break;
    case 4:
      for (size_t i = 0, n = 1 + pick(64); i < n; ++i) b.push_back(static_cast<uint8_t>(rng()));
      break;
    case 5: {
      const double values[] = {
          1e308,  -1e308, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(),
          5.4e28, -0.0};
      for (int i = 0, n = 1 + static_cast<int>(rng() % 4); i < n && b.size() > 16; ++i) {
        const size_t at = 8 + pick(b.size() - 16);
        if (rng() % 3) {
          put_double(b, at, values[rng() % 6]);
        } else {  // an int32 length or enum: the largest, or -1
          const uint32_t v = rng() % 2 ? 0x7fffffffu : 0xffffffffu;
          for (int k = 0; k < 4; ++k) b[at + static_cast<size_t>(k)] = static_cast<uint8_t>(v >> (24 - 8 * k));
        }
      }
      break;
    }
    case 6:
      for (size_t i = 8; i < b.size(); ++i) b[i] = static_cast<uint8_t>(rng());
      break;
    case 7: {  // a message of another channel's type
      const auto& all = mc::channels::kAll;
      const std::string other = all[pick(sizeof(all) / sizeof(all[0]))].name;
      b = message(other, seed, mc::msg::Filler::Size::kRandom);
      break;
    }
  }
  return b;
}

// LCM 1.3.1's UDP multicast fragments (lcm_udpm.c): "LC03", sequence number, message size,
// fragment offset, fragment number, fragment count (big endian); the first carries the channel.
struct RawUdp {
  int fd = -1;
  sockaddr_in to{};
  explicit RawUdp(const std::string& url) {
    std::string host = "239.255.76.67";
    int port = 7667;
    const auto p = url.find("udpm://");
    if (p != std::string::npos) {
      const std::string rest = url.substr(p + 7);
      const auto colon = rest.find(':');
      host = rest.substr(0, colon);
      if (colon != std::string::npos) port = std::atoi(rest.c_str() + colon + 1);
    }
    fd = socket(AF_INET, SOCK_DGRAM, 0);
    const unsigned char ttl = 0, loop = 1;
    setsockopt(fd, IPPROTO_IP, IP_MULTICAST_TTL, &ttl, sizeof(ttl));
    setsockopt(fd, IPPROTO_IP, IP_MULTICAST_LOOP, &loop, sizeof(loop));
    to.sin_family = AF_INET;
    to.sin_port = htons(static_cast<uint16_t>(port));
    inet_pton(AF_INET, host.c_str(), &to.sin_addr);
  }
  ~RawUdp() {
    if (fd >= 0) close(fd);
  }
  void send(const Bytes& packet) const {
    sendto(fd, packet.data(), packet.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
  }
};

void put32(Bytes& b, uint32_t v) {
  for (int k = 3; k >= 0; --k) b.push_back(static_cast<uint8_t>(v >> (8 * k)));
}
void put16(Bytes& b, uint16_t v) {
  b.push_back(static_cast<uint8_t>(v >> 8));
  b.push_back(static_cast<uint8_t>(v));
}

Bytes fragment(uint32_t seq, uint32_t size, uint32_t offset, uint16_t no, uint16_t count, const std::string& channel,
               const uint8_t* data, size_t n) {
  Bytes p;
  put32(p, 0x4c433033), put32(p, seq), put32(p, size), put32(p, offset), put16(p, no), put16(p, count);
  if (no == 0) p.insert(p.end(), channel.begin(), channel.end()), p.push_back(0);
  p.insert(p.end(), data, data + n);
  return p;
}

// A 100 kB depth image in fragments of 16 kB, sent with one fault of `kind` (0: none).
void send_fragments(const RawUdp& udp, uint32_t seq, int kind, std::mt19937_64& rng) {
  mc::depth_image_t img{};
  mc::msg::Filler f(rng(), mc::msg::Filler::Size::kRandom);
  mc::msg::fill(img, f);
  img.width = 250, img.height = 200, img.size = 250 * 200 * 2;  // raw uint16: 100 kB
  img.data.assign(static_cast<size_t>(img.size), 0x03);
  img.encoding = mc::depth_image_t::ENCODING_RAW_U16;
  const Bytes b = encode(img);
  const size_t chunk = 16384;
  const uint16_t count = static_cast<uint16_t>((b.size() + chunk - 1) / chunk);
  std::vector<Bytes> packets;
  for (uint16_t i = 0; i < count; ++i) {
    const size_t off = i * chunk, n = std::min(chunk, b.size() - off);
    uint32_t size = static_cast<uint32_t>(b.size()), offset = static_cast<uint32_t>(off);
    uint16_t c = count;
    if (kind == 4 && i == 1) c = static_cast<uint16_t>(count + 3);        // a wrong count
    if (kind == 5 && i == count - 1) offset = size + 100;                 // past the end
    if (kind == 6 && i == 1) size = static_cast<uint32_t>(b.size() / 2);  // a size that differs
    packets.push_back(fragment(seq, size, offset, i, c, mc::channels::CAMERA_DEPTH, b.data() + off, n));
  }
  if (kind == 1) packets.erase(packets.begin() + static_cast<long>(1 + rng() % (count - 1)));  // one missing
  if (kind == 2) packets.insert(packets.begin() + 2, packets[1]);                              // duplicated
  if (kind == 3) std::shuffle(packets.begin(), packets.end(), rng);                            // reordered
  for (const auto& p : packets) udp.send(p);
}

int usage() {
  std::fprintf(stderr,
               "usage: mc_fuzz [--lcm-url URL] [--seed N] [--messages N per channel] [--rate HZ] [--channels A,B]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string url = std::getenv("LCM_DEFAULT_URL") ? std::getenv("LCM_DEFAULT_URL") : "";
  uint64_t seed = 1;
  long per_channel = 2000;
  double rate = 4000;
  std::vector<std::string> channels;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(a + " needs a value");
      return argv[++i];
    };
    try {
      if (a == "--lcm-url")
        url = value();
      else if (a == "--seed")
        seed = std::stoull(value());
      else if (a == "--messages")
        per_channel = std::stol(value());
      else if (a == "--rate")
        rate = std::stod(value());
      else if (a == "--channels") {
        std::stringstream ss(value());
        for (std::string c; std::getline(ss, c, ',');) channels.push_back(c);
      } else if (a == "--help" || a == "-h")
        return usage(), 0;
      else
        return usage();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "mc_fuzz: %s\n", e.what());
      return 2;
    }
  }
  if (channels.empty())
    for (const auto& c : mc::channels::kAll) channels.push_back(c.name);
  for (const auto& c : channels)
    if (!mc::channels::with_channel_type(c, [](auto) {})) {
      std::fprintf(stderr, "mc_fuzz: unknown channel '%s'\n", c.c_str());
      return 2;
    }
  if (!(rate > 0) || per_channel < 0) return usage();
  lcm::LCM lcm(url);
  if (!lcm.good()) {
    std::fprintf(stderr, "mc_fuzz: cannot open LCM at '%s'\n", url.c_str());
    return 1;
  }
  const RawUdp udp(url);
  std::mt19937_64 rng(seed);
  std::map<std::string, long> sent_by_kind;
  long sent = 0;
  const auto period = std::chrono::duration<double>(1.0 / rate);
  auto next = std::chrono::steady_clock::now();
  for (long i = 0; i < per_channel; ++i) {
    for (const auto& c : channels) {
      const int kind = static_cast<int>(rng() % kNumKinds);
      const Bytes b = mutate(c, kind, rng);
      lcm.publish(c, b.data(), static_cast<unsigned>(b.size()));
      ++sent_by_kind[kKinds[kind]], ++sent;
      next += std::chrono::duration_cast<std::chrono::steady_clock::duration>(period);
      std::this_thread::sleep_until(next);
    }
    if (i % 20 == 0) {  // the fragment layer, every 20 rounds
      send_fragments(udp, static_cast<uint32_t>(0x40000000u + i), static_cast<int>(rng() % 7), rng);
      ++sent_by_kind["fragments"], ++sent;
    }
  }
  std::printf("mc_fuzz: sent %ld messages on %zu channels (seed %llu):", sent, channels.size(),
              static_cast<unsigned long long>(seed));
  for (const auto& [kind, n] : sent_by_kind) std::printf(" %s %ld", kind.c_str(), n);
  std::printf("\n");
  return 0;
}
