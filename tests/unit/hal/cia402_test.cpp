// CiA 402 statusword decoding and controlword state machine.
#include <gtest/gtest.h>

#include "arcsym/hal/canopen/cia402.hpp"

namespace co = arcsym::hal::canopen;
using S = co::Cia402State;
using C = co::Cia402Command;

TEST(Cia402, DecodesStatuswordsWithNoiseBits) {
  // Real drives set remote (bit 9), voltage enabled (4), target reached (10), etc.
  EXPECT_EQ(co::decode_statusword(0x0000), S::NotReadyToSwitchOn);
  EXPECT_EQ(co::decode_statusword(0x0250), S::SwitchOnDisabled);
  EXPECT_EQ(co::decode_statusword(0x0231), S::ReadyToSwitchOn);
  EXPECT_EQ(co::decode_statusword(0x0233), S::SwitchedOn);
  EXPECT_EQ(co::decode_statusword(0x1637), S::OperationEnabled);
  EXPECT_EQ(co::decode_statusword(0x0217), S::QuickStopActive);
  EXPECT_EQ(co::decode_statusword(0x021F), S::FaultReactionActive);
  EXPECT_EQ(co::decode_statusword(0x2218), S::Fault);
  // Bit 5 (quick stop) distinguishes Operation Enabled from Quick Stop Active.
  EXPECT_EQ(co::decode_statusword(0x0027), S::OperationEnabled);
  EXPECT_EQ(co::decode_statusword(0x0007), S::QuickStopActive);
  // Fault and Fault Reaction Active leave bit 5 (quick stop) undefined (CiA 402 table 30:
  // xxxx xxxx x0xx 1000): a drive that keeps it set is in Fault all the same.
  EXPECT_EQ(co::decode_statusword(0x0028), S::Fault);
  EXPECT_EQ(co::decode_statusword(0x0238), S::Fault);
  EXPECT_EQ(co::decode_statusword(0x002F), S::FaultReactionActive);
  // Switch-on-disabled with ready bit set matches no state.
  EXPECT_EQ(co::decode_statusword(0x0041), S::Unknown);
}

TEST(Cia402, StateBitsRoundTrip) {
  for (S s : {S::NotReadyToSwitchOn, S::SwitchOnDisabled, S::ReadyToSwitchOn, S::SwitchedOn,
              S::OperationEnabled, S::QuickStopActive, S::FaultReactionActive, S::Fault}) {
    EXPECT_EQ(co::decode_statusword(co::statusword_state_bits(s)), s) << co::to_string(s);
  }
}

TEST(Cia402, DecodesControlwordCommands) {
  EXPECT_EQ(co::decode_controlword(0x0006, 0), C::Shutdown);
  EXPECT_EQ(co::decode_controlword(0x0007, 0), C::SwitchOn);
  EXPECT_EQ(co::decode_controlword(0x000F, 0), C::EnableOperation);
  EXPECT_EQ(co::decode_controlword(0x0002, 0), C::QuickStop);
  EXPECT_EQ(co::decode_controlword(0x000B, 0), C::QuickStop);  // bit 2 low, bit 1 high
  EXPECT_EQ(co::decode_controlword(0x0000, 0), C::DisableVoltage);
  EXPECT_EQ(co::decode_controlword(0x000D, 0), C::DisableVoltage);  // bit 1 low wins
  EXPECT_EQ(co::decode_controlword(0x000E, 0), C::Shutdown);
  // Fault reset acts on the rising edge of bit 7 only.
  EXPECT_EQ(co::decode_controlword(0x0080, 0x0000), C::FaultReset);
  EXPECT_EQ(co::decode_controlword(0x0080, 0x0080), C::None);
  EXPECT_EQ(co::decode_controlword(0x008F, 0x000F), C::FaultReset);
}

TEST(Cia402, TransitionsOfFigure17) {
  S s = S::SwitchOnDisabled;
  s = co::next_state(s, C::Shutdown);
  EXPECT_EQ(s, S::ReadyToSwitchOn);
  s = co::next_state(s, C::SwitchOn);
  EXPECT_EQ(s, S::SwitchedOn);
  s = co::next_state(s, C::EnableOperation);
  EXPECT_EQ(s, S::OperationEnabled);
  EXPECT_EQ(co::next_state(s, C::SwitchOn), S::SwitchedOn);              // 5: disable operation
  EXPECT_EQ(co::next_state(s, C::Shutdown), S::ReadyToSwitchOn);         // 8
  EXPECT_EQ(co::next_state(s, C::DisableVoltage), S::SwitchOnDisabled);  // 9
  s = co::next_state(s, C::QuickStop);
  EXPECT_EQ(s, S::QuickStopActive);                                       // 11
  EXPECT_EQ(co::next_state(s, C::Shutdown), S::QuickStopActive);          // no such transition
  EXPECT_EQ(co::next_state(s, C::EnableOperation), S::OperationEnabled);  // 16
  EXPECT_EQ(co::next_state(s, C::DisableVoltage), S::SwitchOnDisabled);   // 12
  // Enable straight from Ready to Switch On (3 + 4), and no shortcut from Switch On Disabled.
  EXPECT_EQ(co::next_state(S::ReadyToSwitchOn, C::EnableOperation), S::OperationEnabled);
  EXPECT_EQ(co::next_state(S::SwitchOnDisabled, C::EnableOperation), S::SwitchOnDisabled);
  // Fault leaves only by fault reset.
  EXPECT_EQ(co::next_state(S::Fault, C::EnableOperation), S::Fault);
  EXPECT_EQ(co::next_state(S::Fault, C::FaultReset), S::SwitchOnDisabled);
}

TEST(Cia402, MasterSequenceReachesOperationEnabledFromEveryState) {
  for (S start : {S::SwitchOnDisabled, S::ReadyToSwitchOn, S::SwitchedOn, S::QuickStopActive,
                  S::Fault, S::OperationEnabled}) {
    S s = start;
    std::uint16_t cw_prev = 0x0080;  // worst case: bit 7 already high
    int steps = 0;
    for (; steps < 10 && s != S::OperationEnabled; ++steps) {
      const std::uint16_t cw = co::controlword_toward_enabled(s, cw_prev);
      s = co::next_state(s, co::decode_controlword(cw, cw_prev));
      cw_prev = cw;
    }
    EXPECT_EQ(s, S::OperationEnabled) << "from " << co::to_string(start);
    EXPECT_LE(steps, 6) << "from " << co::to_string(start);
  }
}
