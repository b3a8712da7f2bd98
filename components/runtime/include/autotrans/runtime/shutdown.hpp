// SIGINT/SIGTERM/SIGHUP handling: the first signal asks every loop to stop so that
// destructors run and DDS removes its shared-memory files; a second SIGINT or SIGTERM
// exits at once, unless the process has participants of its own to stop first (the
// launcher), which counts the signals instead and acts on them itself. SIGHUP (the
// terminal closed, or the launcher died: its participants' parent-death signal) only
// ever asks to stop, however often it comes.
#pragma once

#include <chrono>

namespace autotrans::runtime {

enum class SecondSignal {
  Exit,   // _exit(128 + signal): a participant whose shutdown hangs still ends on a second Ctrl-C
  Count,  // only counted (shutdown_signals()): exiting would orphan the caller's children
};

void install_shutdown_handlers();
// What a second signal does (default Exit); holds whenever the handlers are installed.
void set_second_signal(SecondSignal action);
bool shutdown_requested();
void request_shutdown();
// Asks every loop to stop, as request_shutdown(), and the process to end with `code`
// (participant_main returns it): kRelinkExitCode for a participant to be started again.
void request_exit(int code);
// The code asked for by request_exit, 0 if none.
int requested_exit_code();
// SIGINT and SIGTERM received so far.
int shutdown_signals();
// Sleeps up to `timeout`, returning early (true) when shutdown is requested.
bool wait_for_shutdown(std::chrono::nanoseconds timeout);

}  // namespace autotrans::runtime
