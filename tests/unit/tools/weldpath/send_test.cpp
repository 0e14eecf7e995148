// `weldpath send` and `weldpath status` in-process against the intake server and a fake cycle:
// the exit status a user sees for a completed path, a rejected file and a late rejection.
#include <gtest/gtest.h>

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <thread>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/firmware/intake_server.hpp"
#include "arcsym/firmware/protocol_cell.hpp"
#include "arcsym/kinematics/pipe_bride.hpp"
#include "cell_option.hpp"
#include "controller_cell.hpp"
#include "fake_cycle.hpp"
#include "scratch_dir.hpp"
#include "send_command.hpp"
#include "status_command.hpp"

namespace weldpath {
namespace {

namespace fw = arcsym::firmware;

class SendTest : public ::testing::Test {
 protected:
  virtual void configure(fw::WeldctlConfig&) {}
  void SetUp() override {
    config.controller.dt = 0.04;  // coarse: short dry runs
    config.listen_port = 0;
    configure(config);
    cycle = std::make_unique<fw::testing::FakeCycle>(ring, mailbox, board, config.cell.home);
    server = std::make_unique<fw::IntakeServer>(config, ring, mailbox, board);
    char err[160];
    ASSERT_TRUE(server->listen(err, sizeof err)) << err;
    thread = std::thread([this] { server->run(quit); });
    args.to = "127.0.0.1:" + std::to_string(server->port());
    args.quiet = true;
    args.telemetry_ms = 20;
  }
  void TearDown() override {
    quit = true;
    thread.join();
  }
  /// A CSV of the pipe-bride's first `seconds`, a row every 0.2 s; `edit` may spoil one.
  static std::string csv(const std::string& name, double seconds, int spoil_row = -1) {
    const std::string path = (arcsym::testing::scratch_dir() / name).string();
    std::ofstream f(path);
    f << "t,px,py,pz,qx,qy,qz\n";
    int row = 0;
    for (double t = 0.0; t <= seconds + 1e-9; t += 0.2, ++row) {
      const arcsym::PathSample s = arcsym::pipe_bride_sample(arcsym::PipeBride{}, t);
      const double dz = row >= spoil_row && spoil_row >= 0 ? 0.05 : 0.0;
      f << t << "," << s.pose.p.x() << "," << s.pose.p.y() << "," << s.pose.p.z() + dz << ","
        << s.pose.R(0, 2) << "," << s.pose.R(1, 2) << "," << s.pose.R(2, 2) << "\n";
    }
    return path;
  }

  fw::WeldctlConfig config;  // strategy mid: five-DOF samples need the virtual joint
  fw::WeldPathRing ring;
  fw::CommandMailbox mailbox;
  fw::StatusBoard board;
  std::unique_ptr<fw::testing::FakeCycle> cycle;
  std::unique_ptr<fw::IntakeServer> server;
  std::atomic<bool> quit{false};
  std::thread thread;
  SendArgs args;
};

TEST_F(SendTest, CsvPathCompletesWithExitZero) {
  args.path = csv("good.csv", 20.0);
  EXPECT_EQ(run_send(args), 0);
  EXPECT_EQ(cycle->executed.load(), 514u);  // 20 s and a 0.5 s ramp at 40 ms, both ends
  StatusArgs st;
  st.to = args.to;
  EXPECT_EQ(run_status(st), 0);
}

TEST_F(SendTest, JumpInAFileIsRejectedWithExitOneAndNothingMoves) {
  args.path = csv("jump.csv", 10.0, 20);
  EXPECT_EQ(run_send(args), 1);
  EXPECT_EQ(cycle->starts.load(), 0u);
}

TEST_F(SendTest, LateRejectionOfTheGeneratedPipeBrideStopsTheRunWithExitOne) {
  // Mid strategy at the default placement: joint 3 comes within the margin late in the turn
  // (sample ~5754 of 7000), beyond the ring's prefill, so the run starts and is then stopped.
  args.path = "pipe-bride";
  EXPECT_EQ(run_send(args), 1);
  EXPECT_EQ(cycle->starts.load(), 1u);
  EXPECT_EQ(cycle->stops.load(), 1u);
  EXPECT_LT(cycle->executed.load(), 5754u);
}

TEST_F(SendTest, UnreachableServerIsAOneLineError) {
  args.to = "127.0.0.1:1";
  try {
    run_send(args);
    ADD_FAILURE() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot connect to 127.0.0.1:1"), std::string::npos)
        << e.what();
  }
}

/// A key file as `tools/arcsym intake-key` writes it (0600), with key bytes `seed`, 7 seed, ...
std::string key_file(const std::string& name, std::uint8_t seed, fw::protocol::IntakeKey* key) {
  const std::string path = (arcsym::testing::scratch_dir() / name).string();
  std::filesystem::remove(path);
  std::ofstream f(path);
  char hex[3];
  for (std::size_t i = 0; i < fw::protocol::kKeySize; ++i) {
    const auto b = static_cast<std::uint8_t>(seed + 7 * i);
    if (key) key->bytes[i] = b;
    std::snprintf(hex, sizeof hex, "%02x", b);
    f << hex;
  }
  f << "\n";
  f.close();
  std::filesystem::permissions(
      path, std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  if (key) key->set = true;
  return path;
}

#ifndef ARCSYM_SOURCE_DIR
#error "ARCSYM_SOURCE_DIR must name the source tree"
#endif
const std::string kCells = std::string(ARCSYM_SOURCE_DIR) + "/firmware/cells/";

/// weldctl running the UR5e cell (its joints written out, as the target reads it).
class Ur5eSendTest : public SendTest {
 protected:
  void configure(fw::WeldctlConfig& c) override {
    const arcsym::cell::Cell ur5e = load_cell(kCells + "ur5e-torch.toml");
    arcsym::cell::CellResult r =
        arcsym::cell::parse_cell(arcsym::cell::resolved_cell_text(ur5e), "ur5e.resolved.toml", ".");
    ASSERT_TRUE(r.ok) << r.error;
    c.cell = r.cell;
  }
};

TEST_F(Ur5eSendTest, AnotherCellIsRefusedWithBothCellsNamed) {
  // The Puma's cell file against a UR5e weldctl: refused before anything is sent, naming both.
  args.path = csv("good.csv", 20.0);
  args.cell = kCells + "puma560-torch.toml";
  try {
    run_send(args);
    FAIL() << "a plan for another cell was sent";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("puma560-torch (sha256 "), std::string::npos) << m;
    EXPECT_NE(m.find("weldctl runs cell ur5e-torch (sha256 "), std::string::npos) << m;
  }
  EXPECT_EQ(cycle->executed.load(), 0u);
  StatusArgs st;
  st.to = args.to;
  st.cell = args.cell;
  EXPECT_THROW(run_status(st), std::runtime_error);
  st.cell = kCells + "ur5e-torch.toml";  // the URDF form of the same cell is the same cell
  EXPECT_EQ(run_status(st), 0);
}

TEST_F(Ur5eSendTest, WithoutACellTheControllersOwnIsFetchedAndPlannedWith) {
  IntakeClient c(args.to);
  const fw::protocol::HelloAck hello = c.hello();
  EXPECT_STREQ(hello.cell_name.data(), "ur5e-torch");
  const arcsym::cell::Cell got = controller_cell(c, hello, "");
  EXPECT_EQ(got.name, "ur5e-torch");
  EXPECT_EQ(arcsym::cell::cell_identity_text(got), arcsym::cell::cell_identity_text(config.cell));
  EXPECT_EQ(fetch_cell_text(c), arcsym::cell::resolved_cell_text(config.cell));
  // The same cell given by its URDF file is accepted; the default Puma is not.
  EXPECT_EQ(controller_cell(c, hello, kCells + "ur5e-torch.toml").name, "ur5e-torch");
  EXPECT_THROW(controller_cell(c, hello, kCells + "puma560-torch.toml"), std::runtime_error);
}

class KeyedSendTest : public SendTest {
 protected:
  void configure(fw::WeldctlConfig& c) override {
    right = key_file("right.key", 1, &c.intake_key);
    wrong = key_file("wrong.key", 2, nullptr);
  }
  std::string right, wrong;
};

TEST_F(KeyedSendTest, WithTheKeyAPathCompletesAndStatusAnswers) {
  args.path = csv("keyed.csv", 4.0);
  args.key = right;
  EXPECT_EQ(run_send(args), 0);
  EXPECT_EQ(cycle->executed.load(), 114u);  // 4 s and a 0.5 s ramp at 40 ms, both ends
  StatusArgs st;
  st.to = args.to;
  st.key = right;
  EXPECT_EQ(run_status(st), 0);
}

TEST_F(KeyedSendTest, WithoutTheKeyOrWithAnotherOneNothingGetsIn) {
  StatusArgs st;
  st.to = args.to;
  try {
    run_status(st);
    ADD_FAILURE() << "status without the key was answered";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("--key"), std::string::npos) << e.what();
  }
  st.key = wrong;
  try {
    run_status(st);
    ADD_FAILURE() << "status with the wrong key was answered";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("does not prove the key"), std::string::npos) << e.what();
  }
  args.path = csv("keyed.csv", 4.0);
  args.key = wrong;
  EXPECT_ANY_THROW(run_send(args));
  EXPECT_EQ(cycle->starts.load(), 0u);
}

}  // namespace
}  // namespace weldpath
