// Ctrl-C and SIGTERM during long commands: see commands.hpp.
#include <signal.h>

#include "commands.hpp"

namespace crawler::app {

namespace {
volatile sig_atomic_t g_signal = 0;
extern "C" void onInterrupt(int sig) { g_signal = sig; }
}  // namespace

void catchInterrupts() {
  struct sigaction sa {};
  sa.sa_handler = onInterrupt;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESETHAND;  // a second Ctrl-C ends the program at once
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

int interruptSignal() { return g_signal; }

}  // namespace crawler::app
