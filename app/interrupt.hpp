#pragma once
// SIGINT and SIGTERM stop a command promptly and cleanly. The handlers only record the signal
// (async-signal-safe); the long loops (every simulated step of run, demos and render, before
// learn writes its model) call ThrowIfInterrupted, and the exception unwinds through the
// staging folders and temporaries (app/staged_folder.hpp, app/atomic_file.hpp), which remove
// themselves: nothing partial or temporary is left, and an earlier result is untouched.
// main turns it into exit 128 + signal (130 for SIGINT, 143 for SIGTERM). A second signal
// kills the process at once (SA_RESETHAND); the next run into the same folder removes what that
// left (StagedFolder). SIGXFSZ is ignored so that a file size limit makes writes fail with
// EFBIG, reported as an output error, instead of killing the process.
#include <csignal>
#include <stdexcept>

namespace valvesim {

class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number);
  int signal_number() const { return signal_number_; }

 private:
  int signal_number_;
};

/// Installs the handlers; call once, first thing in main.
void InstallInterruptHandlers();

/// The signal received since the handlers were installed, or 0.
int InterruptSignal();

/// Throws Interrupted when a signal was received.
void ThrowIfInterrupted();

/// Holds SIGINT and SIGTERM back for its lifetime (a publication in progress completes; the
/// signal is delivered when it ends).
class DeferInterrupts {
 public:
  DeferInterrupts();
  ~DeferInterrupts();
  DeferInterrupts(const DeferInterrupts&) = delete;
  DeferInterrupts& operator=(const DeferInterrupts&) = delete;

 private:
  sigset_t saved_;
};

}  // namespace valvesim
