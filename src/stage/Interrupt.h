#pragma once
// SIGINT and SIGTERM ask a running scenario to stop at the end of the current cycle; the
// runner then writes a checkpoint and exits cleanly. A second signal terminates at once.
namespace dembreak {

void install_interrupt_handlers();
/// The signal received (SIGINT or SIGTERM), or 0.
int interrupt_requested();

}  // namespace dembreak
