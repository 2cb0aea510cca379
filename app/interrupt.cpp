#include "app/interrupt.hpp"

#include <pthread.h>

#include <string>

namespace valvesim {
namespace {

volatile std::sig_atomic_t g_signal = 0;

extern "C" void RecordSignal(int signal_number) { g_signal = signal_number; }

sigset_t InterruptSet() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

Interrupted::Interrupted(int signal_number)
    : std::runtime_error(signal_number == SIGINT ? "interrupted by SIGINT"
                         : signal_number == SIGTERM
                             ? "interrupted by SIGTERM"
                             : "interrupted by signal " + std::to_string(signal_number)),
      signal_number_(signal_number) {}

void InstallInterruptHandlers() {
  g_signal = 0;
  struct sigaction action {};
  action.sa_handler = RecordSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND;  // a second signal terminates at once
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

int InterruptSignal() { return g_signal; }

void ThrowIfInterrupted() {
  if (const int s = g_signal; s != 0) throw Interrupted(s);
}

DeferInterrupts::DeferInterrupts() {
  const sigset_t set = InterruptSet();
  pthread_sigmask(SIG_BLOCK, &set, &saved_);
}

DeferInterrupts::~DeferInterrupts() { pthread_sigmask(SIG_SETMASK, &saved_, nullptr); }

}  // namespace valvesim
