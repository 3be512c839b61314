// channel_monitor: listens to every channel of the pipeline with its type, checks each
// message as any service would, and reports rates and rejected messages on MC_STATUS.
// Joint names in EST_ROBOT_STATE and ROBOT_COMMAND are checked against ROBOT_MODEL's URDF.
#include <cstdio>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "mc/joint_command_t.hpp"
#include "mc/robot_model_t.hpp"
#include "mc/robot_state_t.hpp"
#include "mc/runtime/service.hpp"

namespace {

// Names of the movable joints of a URDF. A light scan: the full parser lives in libmc.
std::set<std::string> movable_joints(const std::string& urdf) {
  static const std::regex joint(R"(<joint\b[^>]*>)");
  static const std::regex name(R"(\bname\s*=\s*["']([^"']+)["'])");
  static const std::regex type(R"(\btype\s*=\s*["']([^"']+)["'])");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), joint); it != std::sregex_iterator(); ++it) {
    const std::string tag = it->str();
    std::smatch n, t;
    if (std::regex_search(tag, n, name) && std::regex_search(tag, t, type) && t[1] != "fixed") out.insert(n[1]);
  }
  return out;
}

std::string unknown_joint(const std::vector<std::string>& names, const std::set<std::string>& known) {
  if (known.empty()) return "";  // no model yet: nothing to compare with
  for (const auto& n : names)
    if (!known.count(n)) return "unknown joint name '" + n + "'";
  return "";
}

}  // namespace

int main(int argc, char** argv) {
  mc::rt::ConfigSchema schema;
  schema.add("report_period", 2.0, "seconds between rate reports", 0.1, 3600.0);

  return mc::rt::run_service(
      {"channel_monitor", "Checks every pipeline channel and reports rates and rejected messages."}, schema, argc, argv,
      [](mc::rt::Service& svc) {
        std::set<std::string> joints;
        std::map<std::string, int64_t> counts;
        for (const auto& ch : mc::channels::kAll) counts[ch.name] = 0;

        auto count = [&counts](const std::string& channel) { ++counts[channel]; };
        for (const auto& ch : mc::channels::kAll) {
          const std::string channel = ch.name;
          mc::channels::with_channel_type(channel, [&](auto tag) {
            using T = typename decltype(tag)::type;
            if constexpr (std::is_same_v<T, mc::robot_model_t>) {
              svc.subscribe<T>(channel, [&](const T& m, const mc::rt::Received& r) {
                joints = movable_joints(m.urdf);
                count(r.channel);
              });
            } else if constexpr (std::is_same_v<T, mc::robot_state_t> || std::is_same_v<T, mc::joint_command_t>) {
              svc.subscribe<T>(
                  channel, [&](const T&, const mc::rt::Received& r) { count(r.channel); },
                  [&](const T& m) { return unknown_joint(m.joint_name, joints); });
            } else {
              svc.subscribe<T>(channel, [&](const T&, const mc::rt::Received& r) { count(r.channel); });
            }
          });
        }

        const double period = svc.config().get<double>("report_period");
        int64_t rejected_before = 0;
        svc.every(period, [&] {
          std::ostringstream s;
          for (auto& [channel, n] : counts) {
            if (n) {  // "1000 Hz", "30.0 Hz", "0.50 Hz": never 1e+03
              const double hz = n / period;
              char rate[32];
              std::snprintf(rate, sizeof rate, hz >= 100 ? "%.0f" : hz >= 10 ? "%.1f" : "%.2f", hz);
              s << channel << " " << rate << " Hz; ";
            }
            n = 0;
          }
          const int64_t rejected = svc.counters().rejected - rejected_before;
          rejected_before = svc.counters().rejected;
          if (rejected == 0) {
            svc.set_state(mc::rt::Service::State::kOk, s.str().empty() ? "no traffic" : s.str());
          } else {
            svc.report(std::to_string(rejected) + " rejected in the last period; " + s.str());
          }
        });
        return svc.run();
      });
}
