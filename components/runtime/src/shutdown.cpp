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
std::atomic<int> g_exit_code{0};
std::atomic<bool> g_exit_on_second{true};

void on_signal(int signal_number) {
  // A hang-up may come more than once (from the terminal and from the shell, or once per
  // thread of a dying launcher as its parent-death signal): it never means "now".
  if (signal_number != SIGHUP && g_signal_count.fetch_add(1) >= 1 && g_exit_on_second.load())
    _exit(128 + signal_number);  // stop now
  g_requested.store(true);
}

}  // namespace

void install_shutdown_handlers() {
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // The terminal closed, or the launcher that started this process is gone: stop the same way.
  sigaction(SIGHUP, &action, nullptr);
  // A write to a closed pipe (`autotrans topic echo X | head -1`) fails with EPIPE instead
  // of killing the process before DDS removed its shared memory; the writer ends on it.
  signal(SIGPIPE, SIG_IGN);
}

void set_second_signal(SecondSignal action) { g_exit_on_second.store(action == SecondSignal::Exit); }

bool shutdown_requested() { return g_requested.load(); }

void request_shutdown() { g_requested.store(true); }

void request_exit(int code) {
  g_exit_code.store(code);
  g_requested.store(true);
}

int requested_exit_code() { return g_exit_code.load(); }

int shutdown_signals() { return g_signal_count.load(); }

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
