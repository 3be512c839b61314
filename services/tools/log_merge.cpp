#include "log_merge.hpp"

#include <lcm/lcm-cpp.hpp>

#include <stdexcept>

namespace mc::tools {

MergeCounts merge_logs(const std::string& first, const std::string& second, const std::string& out) {
  lcm::LogFile a(first, "r"), b(second, "r"), o(out, "w");
  if (!a.good()) throw std::runtime_error("cannot read " + first);
  if (!b.good()) throw std::runtime_error("cannot read " + second);
  if (!o.good()) throw std::runtime_error("cannot write " + out);
  MergeCounts n;
  // readNextEvent() reuses one event per LogFile: copy before writing
  auto write = [&](const lcm::LogEvent* e, int64_t number) {
    lcm::LogEvent c = *e;
    c.eventnum = number;
    if (o.writeEvent(&c) != 0) throw std::runtime_error("cannot write " + out + " (is the disk full?)");
  };
  const lcm::LogEvent* ea = a.readNextEvent();
  const lcm::LogEvent* eb = b.readNextEvent();
  for (int64_t number = 0; ea || eb; ++number) {
    if (ea && (!eb || ea->timestamp <= eb->timestamp)) {
      write(ea, number), ++n.first;
      ea = a.readNextEvent();
    } else {
      write(eb, number), ++n.second;
      eb = b.readNextEvent();
    }
  }
  return n;
}

}  // namespace mc::tools
