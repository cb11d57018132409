#include "stage/Interrupt.h"

#include <csignal>

namespace dembreak {

namespace {
volatile std::sig_atomic_t received = 0;

extern "C" void on_signal(int sig) {
  received = sig;
  std::signal(sig, SIG_DFL);
}
}  // namespace

void install_interrupt_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

int interrupt_requested() { return received; }

}  // namespace dembreak
