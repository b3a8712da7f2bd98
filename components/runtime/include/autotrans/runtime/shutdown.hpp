// SIGINT/SIGTERM handling: the first signal asks every loop to stop so that
// destructors run and DDS removes its shared-memory files; a second one exits at once.
#pragma once

#include <chrono>

namespace autotrans::runtime {

void install_shutdown_handlers();
bool shutdown_requested();
void request_shutdown();
// Sleeps up to `timeout`, returning early (true) when shutdown is requested.
bool wait_for_shutdown(std::chrono::nanoseconds timeout);

}  // namespace autotrans::runtime
