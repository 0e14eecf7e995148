// The cell file reader: the shipped Puma cell is the built-in model bit for bit, the other forms
// (modified DH, joints written out, resolved text) describe the same robot, and every bad cell is
// refused before anything moves with the file, line and reason.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <regex>
#include <sstream>

#include "arcsym/cell/cell_file.hpp"
#include "arcsym/kinematics/kinematics.hpp"

namespace arcsym::cell {
namespace {

#ifndef ARCSYM_SOURCE_DIR
#error "ARCSYM_SOURCE_DIR must name the source tree"
#endif
const std::string kCells = std::string(ARCSYM_SOURCE_DIR) + "/firmware/cells/";

template <typename M>
bool same_bits(const M& a, const M& b) {
  return std::memcmp(a.data(), b.data(), sizeof(double) * a.size()) == 0;
}

TEST(CellFile, ShippedPumaCellIsTheBuiltInModelBitForBit) {
  const CellResult r = load_cell_file(kCells + "puma560-torch.toml");
  ASSERT_TRUE(r.ok) << r.error;
  const Cell want = puma560_cell();
  const Cell& got = r.cell;
  EXPECT_EQ(got.name, "puma560-torch");
  ASSERT_EQ(got.model.chain.kind(), Chain::Kind::dh);
  for (int i = 0; i < kChainJoints; ++i) {
    const DhRow& a = got.model.chain.dh().rows()[i];
    const DhRow& b = want.model.chain.dh().rows()[i];
    EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << "row " << i + 1;
  }
  EXPECT_TRUE(same_bits(got.model.limits.min, want.model.limits.min));
  EXPECT_TRUE(same_bits(got.model.limits.max, want.model.limits.max));
  EXPECT_TRUE(same_bits(got.model.theta_R, want.model.theta_R));
  EXPECT_TRUE(same_bits(got.home, want.home));
  EXPECT_TRUE(same_bits(got.model.tool.p, want.model.tool.p));
  EXPECT_TRUE(same_bits(got.model.tool.R, want.model.tool.R));
  for (std::size_t i = 0; i < 6; ++i) {
    const CellDrive& a = got.drives[i];
    const CellDrive& b = want.drives[i];
    EXPECT_EQ(a.node_id, b.node_id);
    EXPECT_EQ(a.encoder.counts_per_motor_rev, b.encoder.counts_per_motor_rev);
    EXPECT_EQ(a.encoder.gear_ratio, b.encoder.gear_ratio);
    EXPECT_EQ(a.encoder.direction, b.encoder.direction);
    EXPECT_EQ(a.encoder.offset_counts, b.encoder.offset_counts);
    EXPECT_EQ(a.max_velocity, b.max_velocity);
    EXPECT_EQ(a.max_acceleration, b.max_acceleration);
    EXPECT_EQ(a.setup.min_position_counts, b.setup.min_position_counts);
    EXPECT_EQ(a.setup.max_position_counts, b.setup.max_position_counts);
    EXPECT_EQ(a.setup.rpdo1.count, 2);
    EXPECT_EQ(a.setup.tpdo1.entries[1].index, hal::canopen::kPositionActual);
  }
  // Joint 3 runs reversed: its lower joint limit is the drive's upper count limit.
  EXPECT_GT(got.drives[2].setup.max_position_counts, 0);
  EXPECT_EQ(got.drives[2].setup.max_position_counts,
            hal::joint_to_counts(got.drives[2].encoder, got.model.limits.min(2)).counts);
}

/// The Puma cell with `edit` applied: a line replaced (regex) or text appended.
std::string puma_text(const std::string& pattern = "", const std::string& replacement = "") {
  std::ifstream f(kCells + "puma560-torch.toml");
  std::stringstream ss;
  ss << f.rdbuf();
  if (pattern.empty()) return ss.str();
  const std::string out = std::regex_replace(ss.str(), std::regex(pattern), replacement,
                                             std::regex_constants::format_first_only);
  EXPECT_NE(out, ss.str()) << "pattern " << pattern << " matched nothing";
  return out;
}

CellResult parse(const std::string& text) {
  return parse_cell(text, "cell.toml", kCells);
}

// Found by the fuzz harness cell_file: toml++ asserted (a debug build aborted) on a key that
// starts with '=' before reporting it; the cell must be refused with its line instead.
TEST(CellFile, KeyOfNoCharactersIsRefusedWithItsLine) {
  for (const char* text : {"[=]\n", "[robot]\n[ = 0.001\n"}) {
    const CellResult r = parse_cell(text, "bad.toml", ".");
    EXPECT_FALSE(r.ok) << text;
    EXPECT_EQ(r.error.rfind("bad.toml:", 0), 0u) << r.error;
  }
}

TEST(CellFile, ResolvedTextDescribesTheSameRobot) {
  const Cell puma = puma560_cell();
  const std::string text = resolved_cell_text(puma);
  const CellResult r = parse(text);
  ASSERT_TRUE(r.ok) << r.error << "\n" << text;
  EXPECT_EQ(r.cell.model.chain.kind(), Chain::Kind::joints);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 500; ++k) {
    Vec7 q;
    for (int i = 0; i < 7; ++i) q(i) = u(rng);
    const ChainState a = chain_state(puma.model.chain, q);
    const ChainState b = chain_state(r.cell.model.chain, q);
    ASSERT_LT((a.tool.p - b.tool.p).norm(), 1e-14);
    ASSERT_LT((a.tool.R - b.tool.R).norm(), 1e-14);
    ASSERT_LT((a.J - b.J).norm(), 1e-13);
    const Pose fa = flange_frame(puma.model.chain, puma.model.tool, q.head<6>());
    const Pose fb = flange_frame(r.cell.model.chain, r.cell.model.tool, q.head<6>());
    ASSERT_LT((fa.p - fb.p).norm(), 1e-14);
  }
  EXPECT_TRUE(same_bits(r.cell.model.limits.min, puma.model.limits.min));
  EXPECT_TRUE(same_bits(r.cell.home, puma.home));
  EXPECT_EQ(r.cell.drives[2].encoder.direction, -1);
}

TEST(CellFile, TiltedTorchGivesAJointChainWhoseTipIsFlangeTimesTool) {
  const CellResult r = parse(
      puma_text(R"(xyz = \[0\.0, 0\.0, -0\.2\])", "xyz = [0.01, 0.0, 0.35]\nrpy_deg = [0, 22, 0]"));
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.cell.model.chain.kind(), Chain::Kind::joints);
  Vec7 q = (Vec7() << 0.3, -1.2, 2.0, 0.4, 0.7, -0.5, 0.0).finished();
  const Pose f = flange_frame(r.cell.model.chain, r.cell.model.tool, q.head<6>());
  const Pose t = forward_kinematics(r.cell.model.chain, q);
  const Mat3 Ry =
      Eigen::AngleAxisd(22.0 * std::numbers::pi / 180.0, Vec3::UnitY()).toRotationMatrix();
  EXPECT_LT((t.R - f.R * Ry).norm(), 1e-14);
  EXPECT_LT((t.p - (f.p + f.R * Vec3(0.01, 0.0, 0.35))).norm(), 1e-14);
}

struct Bad {
  const char* what;
  std::string text;
  const char* message;  // regex the error must match
};

TEST(CellFile, BadCellsAreRefusedWithLineAndReason) {
  const std::string five_rows = puma_text(
      R"(  \{ a = 0\.0,     d = 0\.7294, alpha = 0\.5235987755982988 \},   # pi/6\n)", "");
  const std::string seven_rows =
      puma_text(R"(\]\n\n\[limits\])", "  { a = 0.0, d = 0.1, alpha = 0.0 },\n]\n\n[limits]");
  const Bad cases[] = {
      {"five joints", five_rows,
       R"(^cell\.toml:1[0-9]: robot\.rows must hold exactly six rows.*has 5)"},
      {"seven joints", seven_rows, R"(robot\.rows must hold exactly six rows.*has 7)"},
      {"inverted limits", puma_text(R"(max_deg = \[160, 45,)", "max_deg = [160, -230,"),
       R"(^cell\.toml:2[0-9]: joint 2 \(joint 2\): the limits are inverted)"},
      {"non-finite limit", puma_text(R"(min_deg = \[-160,)", "min_deg = [nan,"),
       R"(^cell\.toml:2[0-9]: limits\.min_deg\[0\] must be a number)"},
      {"zero electrode axis",
       puma_text(R"(xyz = \[0\.0, 0\.0, -0\.2\])", "xyz = [0.0, 0.0, 0.3]\naxis = [0, 0, 0]"),
       R"(^cell\.toml:[0-9]+: tool\.axis \(the electrode axis\) has zero length)"},
      {"zero quaternion",
       puma_text(R"(xyz = \[0\.0, 0\.0, -0\.2\])",
                 "xyz = [0.0, 0.0, 0.3]\nquaternion = [0, 0, 0, 0]"),
       R"(tool\.quaternion .* must have length 1)"},
      {"duplicate node ids", puma_text(R"(node_id = 2)", "node_id = 1"),
       R"(^cell\.toml:[0-9]+: drive\[1\]\.node_id 1 is already the node of another drive)"},
      {"zero gear ratio", puma_text(R"(gear_ratio = 107\.82)", "gear_ratio = 0"),
       R"(^cell\.toml:[0-9]+: drive\[1\]\.gear_ratio must be positive)"},
      {"five drives", puma_text(R"(\[\[drive\]\]\nnode_id = 6\n(?:[a-z_]+ = [^\n]*\n)*)", ""),
       R"(^cell\.toml:[0-9]+: the cell must describe six drives .*it has 5\))"},
      {"unknown key", puma_text(R"(\[tool\])", "[tool]\nlength = 3"),
       R"(unknown key tool\.length)"},
      {"unknown section", puma_text() + "\n[torch]\nx = 1\n", R"(unknown section \[torch\])"},
      {"no robot", "[tool]\nxyz = [0, 0, 0.1]\n", R"(no \[robot\])"},
      {"two robot forms", puma_text(R"(dh = "standard")", "dh = \"standard\"\nurdf = \"x.urdf\""),
       R"(exactly one of dh)"},
      {"urdf without a reader",
       puma_text(R"(dh = "standard"\nrows = \[\n(?:[^\n]*\n)*?\]\n)",
                 "urdf = \"ur5e.urdf\"\nbase_link = \"b\"\ntip_link = \"t\"\n"),
       R"(robot\.urdf: this program reads no URDF.*weldpath cell resolve)"},
      {"home outside the limits", puma_text(R"(theta = \[1\.5707963267948966)", "theta = [3.0"),
       R"(home: joint 1 \(joint 1\) lies outside its limits)"},
      {"bad PDO entry",
       puma_text(R"(max_acceleration = 30\.0\n# PDO)",
                 "max_acceleration = 30.0\nrpdo1 = [\"6040:00:12\"]\n# PDO"),
       R"(drive\[5\]\.rpdo1\[0\] must be "IIII:SS:BITS")"},
      {"PDO without the target",
       puma_text(R"(max_acceleration = 30\.0\n# PDO)",
                 "max_acceleration = 30.0\nrpdo1 = [\"6040:00:16\"]\n# PDO"),
       R"(must map 0x6040:00 and 0x607A:00)"},
      {"PDO too long",
       puma_text(R"(max_acceleration = 30\.0\n# PDO)",
                 "max_acceleration = 30.0\ntpdo1 = [\"6041:00:16\", \"6064:00:32\", "
                 "\"606C:00:32\"]\n# PDO"),
       R"(maps 80 bits; a classical CAN frame carries 64)"},
      {"modified DH named wrongly", puma_text(R"(dh = "standard")", "dh = \"craig\""),
       R"(robot\.dh must be "standard")"},
      {"rows beside a URDF",
       puma_text(R"(dh = "standard")", "urdf = \"x.urdf\"\nbase_link = \"a\"\ntip_link = \"b\""),
       R"(^cell\.toml:1[0-9]: robot\.rows does not belong to a robot given by a URDF)"},
      {"a tip link beside DH rows",
       puma_text(R"(dh = "standard")", "dh = \"standard\"\ntip_link = \"tool0\""),
       R"(robot\.tip_link does not belong to a robot given by dh rows)"},
      {"no tool at all", puma_text(R"(\[tool\]\n(?:#[^\n]*\n)*xyz = \[0\.0, 0\.0, -0\.2\]\n)", ""),
       R"(^cell\.toml: the cell has no \[tool\])"},
      {"both min and min_deg", puma_text(R"(min_deg = )", "min = [0,0,0,0,0,0]\nmin_deg = "),
       R"(give min or min_deg, not both)"},
  };
  for (const Bad& b : cases) {
    const CellResult r = parse(b.text);
    EXPECT_FALSE(r.ok) << b.what;
    EXPECT_TRUE(std::regex_search(r.error, std::regex(b.message))) << b.what << ": " << r.error;
  }
}

TEST(CellFile, ResolvedTextQuotesNames) {
  Cell c = puma560_cell();
  c.description = "a \"quoted\" torch\\path";
  c.joint_names[0] = "j\"1";
  const CellResult r = parse(resolved_cell_text(c));
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.cell.description, c.description);
  EXPECT_EQ(r.cell.joint_names[0], "j\"1");
}

TEST(CellFile, MissingFileSaysSo) {
  const CellResult r = load_cell_file("/nonexistent/cell.toml");
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.error, "/nonexistent/cell.toml: cannot open the cell file");
}

TEST(CellFile, ModifiedDhRowsDescribeTheSameArm) {
  // Table 1 written as modified DH: row i carries the a and alpha of row i-1, and its own d. The
  // flanges differ by the last standard row's Rx(alpha_6) (pi/6), so compare F_6 turned back.
  const Cell puma = puma560_cell();
  std::string text = "[robot]\ndh = \"modified\"\nrows = [\n";
  const auto& rows = puma.model.chain.dh().rows();
  for (int i = 0; i < 6; ++i) {
    const double a = i ? rows[i - 1].a : 0.0, alpha = i ? rows[i - 1].alpha : 0.0;
    char line[160];
    std::snprintf(line, sizeof line, "  { a = %.17g, d = %.17g, alpha = %.17g },\n", a, rows[i].b,
                  alpha);
    text += line;
  }
  text +=
      "]\n[limits]\nmin_deg = [-160, -225, -45, -110, -100, -266]\n"
      "max_deg = [160, 45, 225, 170, 100, 266]\n[tool]\nxyz = [0, 0, 0]\n";
  for (int i = 1; i <= 6; ++i) text += "[[drive]]\nnode_id = " + std::to_string(i) + "\n";
  const CellResult r = parse(text);
  ASSERT_TRUE(r.ok) << r.error;
  EXPECT_EQ(r.cell.source, ChainSource::modified_dh);
  const Mat3 undo = Eigen::AngleAxisd(-rows[5].alpha, Vec3::UnitX()).toRotationMatrix();
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int k = 0; k < 200; ++k) {
    Vec6 q;
    for (int i = 0; i < 6; ++i) q(i) = u(rng);
    const Pose s = flange_frame(puma.model.chain, puma.model.tool, q);
    const Pose m = flange_frame(r.cell.model.chain, r.cell.model.tool, q);
    ASSERT_LT((s.p - m.p).norm(), 1e-14);
    ASSERT_LT((s.R * undo - m.R).norm(), 1e-14);
  }
}

TEST(CellFile, TheIdentityTextIsTheRobotAndDrivesNotTheirNames) {
  // The built-in cell and the shipped file of the same robot are one cell to the intake; a new
  // name or description leaves it so; a changed limit, home, torch or drive does not.
  const CellResult file = load_cell_file(kCells + "puma560-torch.toml");
  ASSERT_TRUE(file.ok) << file.error;
  const std::string built_in = cell_identity_text(puma560_cell());
  EXPECT_EQ(cell_identity_text(file.cell), built_in);
  EXPECT_EQ(built_in.find("name ="), std::string::npos);
  EXPECT_EQ(built_in.find('#'), std::string::npos);
  Cell c = puma560_cell();
  c.name = "renamed";
  c.description = "another line";
  c.joint_names[2] = "elbow";
  EXPECT_EQ(cell_identity_text(c), built_in);
  const auto differs = [&](void (*edit)(Cell&), const char* what) {
    Cell e = puma560_cell();
    edit(e);
    EXPECT_NE(cell_identity_text(e), built_in) << what;
  };
  differs([](Cell& e) { e.model.limits.max(4) -= 1e-9; }, "a limit");
  differs([](Cell& e) { e.home(0) += 0.1; }, "the home");
  differs([](Cell& e) { e.model.tool.p.z() += 1e-4; }, "the torch");
  differs([](Cell& e) { e.drives[5].node_id = 9; }, "a node id");
  differs([](Cell& e) { e.drives[1].max_velocity = 2.5; }, "a drive rating");
  // Read back from its resolved text, a cell is the same cell.
  const CellResult back = parse_cell(resolved_cell_text(file.cell), "back.toml", ".");
  ASSERT_TRUE(back.ok) << back.error;
  EXPECT_EQ(cell_identity_text(back.cell), built_in);
}

}  // namespace
}  // namespace arcsym::cell
