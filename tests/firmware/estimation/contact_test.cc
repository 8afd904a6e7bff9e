// contact_test.cc: the foot-force contact detector's hysteresis and its handling of bad sensors.
#include "firmware/estimation/contact_state.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fw::estimation {
namespace {

std::array<hal::WrenchMeasurement, hal::kNumFeet> Feet(double fz_left, double fz_right) {
  std::array<hal::WrenchMeasurement, hal::kNumFeet> w{};
  w[0].force_N[2] = fz_left;
  w[1].force_N[2] = fz_right;
  for (auto& f : w) {
    f.freshness.valid = true;
    f.freshness.stale = false;
  }
  return w;
}

TEST(ContactDetector, HysteresisBetweenOffAndOnThresholds) {
  ContactDetector d;
  d.Configure(ContactThresholds{150.0, 50.0});
  EXPECT_EQ(d.Update(Feet(0, 0)), ContactState::kNone);
  EXPECT_EQ(d.Update(Feet(149, 100)), ContactState::kNone);   // below on: still out
  EXPECT_EQ(d.Update(Feet(151, 100)), ContactState::kLeft);   // above on: in
  EXPECT_EQ(d.Update(Feet(60, 100)), ContactState::kLeft);    // between: stays in
  EXPECT_EQ(d.Update(Feet(60, 200)), ContactState::kDouble);
  EXPECT_EQ(d.Update(Feet(49, 200)), ContactState::kRight);   // below off: out
  EXPECT_EQ(d.Update(Feet(100, 51)), ContactState::kRight);   // between: stays out / in
  EXPECT_EQ(d.Update(Feet(100, 10)), ContactState::kNone);
}

TEST(ContactDetector, NoiseAroundOneThresholdDoesNotChatter) {
  ContactDetector d;
  d.Configure(ContactThresholds{150.0, 50.0});
  d.Update(Feet(800, 800));
  int changes = 0;
  ContactState last = d.state();
  for (int k = 0; k < 1000; ++k) {
    const double noise = 40.0 * std::sin(0.7 * k);  // +-40 N around 150 N
    const ContactState s = d.Update(Feet(150.0 + noise, 150.0 - noise));
    changes += s != last;
    last = s;
  }
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(last, ContactState::kDouble);
}

TEST(ContactDetector, InvalidOrNonFiniteSensorKeepsThePreviousState) {
  ContactDetector d;
  d.Configure(ContactThresholds{150.0, 50.0});
  d.Update(Feet(500, 500));
  auto w = Feet(0, std::nan(""));
  w[0].freshness.valid = false;
  EXPECT_EQ(d.Update(w), ContactState::kDouble);
  d.Reset();
  EXPECT_EQ(d.state(), ContactState::kNone);
}

TEST(ContactState, BitsAndNames) {
  EXPECT_TRUE(InContact(ContactState::kLeft, hal::kLeftFoot));
  EXPECT_FALSE(InContact(ContactState::kLeft, hal::kRightFoot));
  EXPECT_TRUE(InContact(ContactState::kDouble, hal::kRightFoot));
  EXPECT_EQ(MakeContactState(true, true), ContactState::kDouble);
  EXPECT_STREQ(ContactStateName(ContactState::kRight), "right");
}

}  // namespace
}  // namespace fw::estimation
