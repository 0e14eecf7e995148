// Node lists of the tools' --nodes options: ids and ranges in the order given, every bad item
// refused with its reason.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "arcsym/tools/node_list.hpp"

namespace arcsym::tools {
namespace {

using Ids = std::vector<std::uint8_t>;

TEST(NodeList, IdsAndRangesInTheOrderGiven) {
  EXPECT_EQ(parse_node_list("1-6", 6), (Ids{1, 2, 3, 4, 5, 6}));
  EXPECT_EQ(parse_node_list("2-4,6", 6), (Ids{2, 3, 4, 6}));
  EXPECT_EQ(parse_node_list("5,1", 6), (Ids{5, 1}));
  EXPECT_EQ(parse_node_list("127", 127), (Ids{127}));
}

TEST(NodeList, BadItemsAreRefusedWithTheirReason) {
  const auto reason = [](const std::string& text, int max_id) -> std::string {
    try {
      parse_node_list(text, max_id);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(reason("0", 6), "node ids are 1..6 (got 0)");
  EXPECT_EQ(reason("1-7", 6), "node ids are 1..6 (got 7)");
  EXPECT_EQ(reason("128", 127), "node ids are 1..127 (got 128)");
  EXPECT_EQ(reason("4-2", 6), "'4-2': a range a-b needs a <= b");
  EXPECT_EQ(reason("", 6), "'' is not a node id or a range a-b");
  EXPECT_EQ(reason("1,,2", 6), "'' is not a node id or a range a-b");
  EXPECT_EQ(reason("1x", 6), "'1x' is not a node id or a range a-b");
  EXPECT_EQ(reason("-3", 6), "'-3' is not a node id or a range a-b");
  EXPECT_EQ(reason("1-", 6), "'1-' is not a node id or a range a-b");
}

TEST(NodeList, AxisMaskHasBitIForNodeIPlusOne) {
  EXPECT_EQ(axis_mask({1, 2, 3, 4, 5, 6}), 0x3F);
  EXPECT_EQ(axis_mask({1, 3, 5}), 0x15);
  EXPECT_EQ(axis_mask({}), 0);
}

}  // namespace
}  // namespace arcsym::tools
