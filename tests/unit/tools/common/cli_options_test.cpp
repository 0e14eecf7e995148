// The options the tools share and their one refusal convention: a number list of exactly the
// count asked, a node list parsed with the command line, and every refusal one line on stderr
// with exit 2 (help: exit 0), the caller's defaults kept when an option is absent.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "arcsym/tools/cli_options.hpp"
#include "arcsym/tools/number_list.hpp"

namespace arcsym::tools {
namespace {

std::string refusal(const std::string& text, std::size_t count) {
  try {
    parse_numbers(text, count, "--x");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "accepted";
}

TEST(NumberList, ExactlyTheCountOfFiniteNumbers) {
  EXPECT_EQ(parse_numbers("0.5,-1,2e-3", 3, "--x"), (std::vector<double>{0.5, -1.0, 2e-3}));
  EXPECT_EQ(parse_numbers("7", 1, "--x"), (std::vector<double>{7.0}));
  EXPECT_EQ(refusal("1,2", 3), "--x: expected 3 comma-separated numbers, got 2");
  EXPECT_EQ(refusal("1,2,3,4", 3), "--x: expected 3 comma-separated numbers, got 4");
  EXPECT_EQ(refusal("1,,3", 3), "--x: '' is not a finite number");
  EXPECT_EQ(refusal("1,a,3", 3), "--x: 'a' is not a finite number");
  EXPECT_EQ(refusal("1,inf,3", 3), "--x: 'inf' is not a finite number");
  EXPECT_EQ(refusal("1,nan,3", 3), "--x: 'nan' is not a finite number");
  EXPECT_EQ(refusal("1,2 ,3", 3), "--x: '2 ' is not a finite number");
  EXPECT_EQ(refusal("", 1), "--x: '' is not a finite number");
}

// One command line through parse_command_line: its verdict, and what it wrote on stderr.
struct Parsed {
  std::optional<int> exit;
  std::string err;
  std::vector<std::uint8_t> nodes{1, 2, 3, 4, 5, 6};
  std::vector<double> theta;
};

Parsed parse(std::vector<std::string> args) {
  Parsed p;
  CLI::App app{"tool: a test of the shared options"};
  add_nodes_option(app, p.nodes, 6, "nodes");
  add_numbers_option(app, "--theta", p.theta, 3, "three numbers");
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  p.exit = parse_command_line(app, static_cast<int>(argv.size()), argv.data(), "tool");
  p.err = ::testing::internal::GetCapturedStderr();
  ::testing::internal::GetCapturedStdout();
  return p;
}

TEST(CliOptions, AbsentOptionsKeepTheCallersDefaults) {
  const Parsed p = parse({});
  EXPECT_FALSE(p.exit.has_value());
  EXPECT_EQ(p.nodes, (std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6}));
  EXPECT_TRUE(p.theta.empty());
  EXPECT_EQ(p.err, "");
}

TEST(CliOptions, GoodValuesArriveParsed) {
  const Parsed p = parse({"--nodes", "2-3,6", "--theta", "0.1,-0.2,3"});
  EXPECT_FALSE(p.exit.has_value()) << p.err;
  EXPECT_EQ(p.nodes, (std::vector<std::uint8_t>{2, 3, 6}));
  EXPECT_EQ(p.theta, (std::vector<double>{0.1, -0.2, 3.0}));
}

TEST(CliOptions, EveryRefusalIsOneLineAndExitTwo) {
  for (const std::vector<std::string>& args :
       std::vector<std::vector<std::string>>{{"--nodes", "0-2"},
                                             {"--nodes", "x"},
                                             {"--theta", "1,2"},
                                             {"--theta", "1,b,3"},
                                             {"--no-such-option"},
                                             {"--nodes"}}) {
    const Parsed p = parse(args);
    ASSERT_TRUE(p.exit.has_value()) << args[0];
    EXPECT_EQ(*p.exit, kUsageExit) << args[0];
    EXPECT_EQ(p.err.rfind("tool: error: ", 0), 0u) << p.err;
    EXPECT_NE(p.err.find("(see tool --help)\n"), std::string::npos) << p.err;
    EXPECT_EQ(p.err.find('\n'), p.err.size() - 1) << "more than one line: " << p.err;
  }
  EXPECT_NE(parse({"--nodes", "1-7"}).err.find("node ids are 1..6 (got 7)"), std::string::npos);
  EXPECT_NE(parse({"--theta", "1,2"}).err.find("--theta: expected 3 comma-separated numbers"),
            std::string::npos);
}

TEST(CliOptions, HelpExitsZero) {
  const Parsed p = parse({"--help"});
  ASSERT_TRUE(p.exit.has_value());
  EXPECT_EQ(*p.exit, 0);
}

// A tool with commands (weldpath's shape): run, and cell with its own show and resolve.
Parsed parse_commands(std::vector<std::string> args) {
  Parsed p;
  CLI::App app{"tool: a test of commands"};
  app.require_subcommand(1);
  app.add_subcommand("run", "run it")->add_option("file", p.err);
  CLI::App* cell = app.add_subcommand("cell", "a cell");
  cell->require_subcommand(1);
  cell->add_subcommand("show", "show it");
  cell->add_subcommand("resolve", "resolve it");
  args.insert(args.begin(), "tool");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  p.exit = parse_command_line(app, static_cast<int>(argv.size()), argv.data(), "tool");
  p.err = ::testing::internal::GetCapturedStderr();
  ::testing::internal::GetCapturedStdout();
  return p;
}

TEST(CliOptions, AnUnknownCommandIsRefusedWhateverFollowsIt) {
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"nonsense"}, {"nonsense", "--help"}, {"--help", "nonsense"}, {"nonsense", "run"}}) {
    const Parsed p = parse_commands(args);
    ASSERT_TRUE(p.exit.has_value()) << args[0];
    EXPECT_EQ(*p.exit, kUsageExit) << args[0] << " " << args.back();
    EXPECT_EQ(p.err,
              "tool: error: unknown command 'nonsense' (commands: run, cell) (see tool --help)\n");
  }
  const Parsed nested = parse_commands({"cell", "nonsense", "--help"});
  ASSERT_TRUE(nested.exit.has_value());
  EXPECT_EQ(*nested.exit, kUsageExit);
  EXPECT_EQ(nested.err,
            "tool: error: unknown command 'nonsense' for 'cell' (commands: show, resolve) (see "
            "tool --help)\n");
  // Known commands still get their help, and a command's own argument is not a command.
  for (const std::vector<std::string>& args : std::vector<std::vector<std::string>>{
           {"--help"}, {"run", "--help"}, {"run", "nonsense", "--help"}, {"cell", "--help"}}) {
    const Parsed p = parse_commands(args);
    ASSERT_TRUE(p.exit.has_value()) << args[0];
    EXPECT_EQ(*p.exit, 0) << args[0] << " " << args.back() << ": " << p.err;
  }
  EXPECT_FALSE(parse_commands({"run", "nonsense"}).exit.has_value());
}

}  // namespace
}  // namespace arcsym::tools
