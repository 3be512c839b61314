// Merging LCM logs: the events of two logs, each in time order, into one in time order.
#pragma once

#include <cstdint>
#include <string>

namespace mc::tools {

struct MergeCounts {
  int64_t first = 0, second = 0;  // events taken from each log
};

// Writes the events of `first` and `second` (LCM logs whose timestamps do not decrease) to
// `out` ordered by timestamp, `first`'s event before `second`'s at equal times, numbered
// anew from 0. Throws std::runtime_error naming the file that cannot be read or written.
MergeCounts merge_logs(const std::string& first, const std::string& second, const std::string& out);

}  // namespace mc::tools
