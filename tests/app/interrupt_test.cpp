// SIGINT/SIGTERM handling (app/interrupt.hpp). Each test raises at most one signal: the
// handlers reset after the first (a second one kills, by design).
#include "app/interrupt.hpp"

#include <gtest/gtest.h>

namespace valvesim {
namespace {

TEST(Interrupt, ASignalIsRecordedAndThrownAtTheNextCheck) {
  InstallInterruptHandlers();
  EXPECT_EQ(InterruptSignal(), 0);
  EXPECT_NO_THROW(ThrowIfInterrupted());
  std::raise(SIGTERM);
  EXPECT_EQ(InterruptSignal(), SIGTERM);
  try {
    ThrowIfInterrupted();
    FAIL() << "no exception";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal_number(), SIGTERM);
    EXPECT_STREQ(e.what(), "interrupted by SIGTERM");
  }
}

TEST(Interrupt, DeferredSignalsArriveWhenThePublicationEnds) {
  InstallInterruptHandlers();
  {
    DeferInterrupts defer;
    std::raise(SIGINT);
    EXPECT_EQ(InterruptSignal(), 0);  // held back
  }
  EXPECT_EQ(InterruptSignal(), SIGINT);
}

}  // namespace
}  // namespace valvesim
