// Load for the tests that need a busy machine: threads of the test's process that spin at the
// services' priority until the object goes (or stop() is called).
#pragma once

#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

namespace mc::testing {

class BusyThreads {
 public:
  explicit BusyThreads(int n) {
    for (int k = 0; k < n; ++k)
      threads_.emplace_back([this] {
        volatile uint64_t x = 0;
        while (!stop_.load(std::memory_order_relaxed)) x = x + 1;
      });
  }
  void stop() {
    stop_ = true;
    for (auto& t : threads_)
      if (t.joinable()) t.join();
  }
  ~BusyThreads() { stop(); }
  BusyThreads(const BusyThreads&) = delete;
  BusyThreads& operator=(const BusyThreads&) = delete;

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace mc::testing
