// operator_config_test.cc: fw-robot's `operator` configuration line (defaults, every field,
// errors naming the field) and the operator key file reader (hex content, chmod 600).
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "firmware/app/operator_config.h"
#include "firmware/app/operator_key.h"
#include "firmware/app/robot_config.h"

namespace fw::app {
namespace {

std::string Atlas() {
  std::ifstream in("firmware/app/config/atlas_v5.conf");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string ParseError(const std::string& line, RobotConfig* c) {
  ConfigError e;
  const Status s = ParseRobotConfig(Atlas() + line + "\n", c, &e);
  return s == Status::kOk ? std::string("ok") : std::string(e.message.data());
}

TEST(OperatorConfig, NoLineMeansNoChannelAndTheLineSetsEveryField) {
  auto c = std::make_unique<RobotConfig>();
  ASSERT_EQ(ParseError("", c.get()), "ok");
  EXPECT_FALSE(c->operator_link.enabled);
  ASSERT_EQ(ParseError("operator key_file=/etc/fw/op.key", c.get()), "ok");
  EXPECT_TRUE(c->operator_link.enabled);
  EXPECT_EQ(c->operator_link.bind.addr, 0x7f000001u);
  EXPECT_EQ(c->operator_link.bind.port, 47100);
  EXPECT_EQ(c->operator_link.peer.port, 47101);
  EXPECT_STREQ(c->operator_link.key_file.data(), "/etc/fw/op.key");
  ASSERT_EQ(ParseError("operator bind=10.0.0.2:5000 peer=10.0.0.9:5001 key_file=k heartbeat_ms=150 status_hz=25", c.get()),
            "ok");
  EXPECT_EQ(c->operator_link.bind.addr, 0x0a000002u);
  EXPECT_EQ(c->operator_link.peer.port, 5001);
  EXPECT_EQ(HeartbeatTimeoutCycles(c->operator_link, 1000.0), 150u);
  EXPECT_EQ(StatusPeriodCycles(c->operator_link, 1000.0), 40u);
}

TEST(OperatorConfig, ErrorsNameTheField) {
  auto c = std::make_unique<RobotConfig>();
  EXPECT_EQ(ParseError("operator bind=127.0.0.1:47100", c.get()), "missing key_file=");
  EXPECT_EQ(ParseError("operator key_file=k bind=localhost:1", c.get()),
            "operator bind: expected A.B.C.D:PORT (port 1..65535), got 'localhost:1'");
  EXPECT_EQ(ParseError("operator key_file=k heartbeat_ms=5", c.get()), "heartbeat_ms must lie in [10, 10000]");
  EXPECT_EQ(ParseError("operator key_file=k status_hz=nan", c.get()), "status_hz: 'nan' is not a finite number");
  EXPECT_EQ(ParseError("operator key_file=k colour=red", c.get()), "unknown attribute 'colour'");
  EXPECT_EQ(ParseError("operator key_file=k\noperator key_file=k", c.get()), "second 'operator' line");
}

std::string WriteKey(const std::string& name, const std::string& text, mode_t mode) {
  const std::string path = ::testing::TempDir() + name + std::to_string(::getpid());
  std::FILE* f = std::fopen(path.c_str(), "w");
  std::fputs(text.c_str(), f);
  std::fclose(f);
  ::chmod(path.c_str(), mode);
  return path;
}

TEST(OperatorKey, ReadsHexKeysAndRefusesLooseOrMalformedFiles) {
  op::HmacKey key;
  char why[320];
  const std::string good = WriteKey("k_good", "00112233445566778899AABBCCDDEEFF\n", 0600);
  EXPECT_EQ(LoadOperatorKeyFile(good.c_str(), &key, why, sizeof why), Status::kOk) << why;
  EXPECT_TRUE(key.set());
  EXPECT_EQ(key.block()[9], 0x99);
  const std::string loose = WriteKey("k_loose", "00112233445566778899aabbccddeeff\n", 0644);
  EXPECT_EQ(LoadOperatorKeyFile(loose.c_str(), &key, why, sizeof why), Status::kInvalidInput);
  EXPECT_NE(std::string(why).find("chmod 600"), std::string::npos);
  const std::string shortk = WriteKey("k_short", "0011223344\n", 0600);
  EXPECT_EQ(LoadOperatorKeyFile(shortk.c_str(), &key, why, sizeof why), Status::kParseError);
  const std::string bad = WriteKey("k_bad", "00112233445566778899aabbccddeefg\n", 0600);
  EXPECT_EQ(LoadOperatorKeyFile(bad.c_str(), &key, why, sizeof why), Status::kParseError);
  EXPECT_NE(std::string(why).find("character 32 is not a hex digit"), std::string::npos) << why;
  const std::string two = WriteKey("k_two", "00112233445566778899aabbccddeeff\n\n", 0600);
  EXPECT_EQ(LoadOperatorKeyFile(two.c_str(), &key, why, sizeof why), Status::kParseError);
  EXPECT_EQ(LoadOperatorKeyFile("/nonexistent/op.key", &key, why, sizeof why), Status::kNotFound);
  EXPECT_NE(std::string(why).find("/nonexistent/op.key"), std::string::npos);
  for (const std::string& p : {good, loose, shortk, bad, two}) std::remove(p.c_str());
}

}  // namespace
}  // namespace fw::app
