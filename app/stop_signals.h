#pragma once
// SIGINT and SIGTERM, while a StopSignals lives, set a flag instead of ending the process, so long
// work (a recording, a training run) stops between its steps and leaves its files whole.
#include <atomic>
#include <csignal>

namespace set::app {

// Set by SIGINT/SIGTERM while a StopSignals lives; cleared when one is made.
std::atomic<bool>& stop_requested();

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace set::app
