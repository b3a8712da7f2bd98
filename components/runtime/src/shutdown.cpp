#include "autotrans/runtime/shutdown.hpp"

#include <atomic>
#include <csignal>
#include <cstdlib>
#include <thread>
#include <unistd.h>

namespace autotrans::runtime {

namespace {

std::atomic<int> g_signal_count{0};
std::atomic<bool> g_requested{false};

void on_signal(int signal_number) {
  if (g_signal_count.fetch_add(1) >= 1) _exit(128 + signal_number);  // second signal: stop now
  g_requested.store(true);
}

}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // A closed pipe to `autotrans topic echo | head` must end the process cleanly.
  signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_requested.load(); }

void request_shutdown() { g_requested.store(true); }

bool wait_for_shutdown(std::chrono::nanoseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!shutdown_requested()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) return false;
    std::this_thread::sleep_for(std::min<std::chrono::nanoseconds>(end - now, std::chrono::milliseconds(20)));
  }
  return true;
}

}  // namespace autotrans::runtime
