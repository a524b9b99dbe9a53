// app/interrupts.h.
#include "app/interrupts.h"

#include <csignal>

#include "image/image_library.h"
#include "scene/file_io.h"
#include "validation/povray_runner.h"

namespace phong {

namespace {

constexpr int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

// Async-signal-safe throughout: kill and waitpid (the POV-Ray runs), unlink and rename (the
// undo), sigaction and raise.
extern "C" void undo_and_end(int signal) {
  end_povray_runs();               // validate's: none keeps running, nor starts
  undo_unfinished_replacements();  // the executable's own writes (exports, reports)
  undo_unfinished_image_writes();  // the image module's (its own copy of file_io)
  struct sigaction default_action {};
  default_action.sa_handler = SIG_DFL;
  sigemptyset(&default_action.sa_mask);
  sigaction(signal, &default_action, nullptr);
  raise(signal);  // the usual end and exit status (130 for SIGINT)
}

}  // namespace

void undo_writes_on_interrupt() {
  for (const int signal : kSignals) {
    struct sigaction current {};
    if (sigaction(signal, nullptr, &current) != 0 || current.sa_handler != SIG_DFL) continue;
    struct sigaction action {};
    action.sa_handler = undo_and_end;
    sigemptyset(&action.sa_mask);
    for (const int other : kSignals) sigaddset(&action.sa_mask, other);  // one undo at a time
    sigaction(signal, &action, nullptr);
  }
}

}  // namespace phong
