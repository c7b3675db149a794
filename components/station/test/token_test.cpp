#include "mavi/station/token.hpp"

#include <gtest/gtest.h>

#include <set>

namespace mavi::station {
namespace {

TEST(Token, Is32HexDigitsAndNeverTheSame) {
  std::set<std::string> seen;
  for (int i = 0; i < 200; ++i) {
    const std::string t = generate_token();
    ASSERT_EQ(t.size(), 32u);
    for (char c : t) EXPECT_TRUE(std::isxdigit(static_cast<unsigned char>(c)) && !std::isupper(c));
    seen.insert(t);
  }
  EXPECT_EQ(seen.size(), 200u);
}

TEST(Token, ComparesWholeTokensOnly) {
  const std::string t = "0123456789abcdef0123456789abcdef";
  EXPECT_TRUE(tokens_equal(t, t));
  EXPECT_FALSE(tokens_equal("", t));
  EXPECT_FALSE(tokens_equal(t.substr(0, 31), t));
  EXPECT_FALSE(tokens_equal(t + "0", t));
  std::string last = t;
  last.back() = '0';
  EXPECT_FALSE(tokens_equal(last, t));
  std::string first = t;
  first.front() = 'x';
  EXPECT_FALSE(tokens_equal(first, t));
  EXPECT_FALSE(tokens_equal("0123456789ABCDEF0123456789ABCDEF", t)) << "case matters";
}

}  // namespace
}  // namespace mavi::station
