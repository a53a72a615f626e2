// UTF-8 checks against the cases of RFC 3629 and Unicode's table 3-7 (Python's strict UTF-8
// decoder agrees on each: bytes.decode("utf-8") succeeds exactly for the valid ones).

#include "garrt/io/utf8.hpp"

#include <gtest/gtest.h>

#include <string>

namespace garrt::io {
namespace {

TEST(Utf8, ValidSequencesOfEveryLength) {
  for (const std::string s : {"", "plain ascii", "caf\xc3\xa9", "\xe2\x82\xac", "\xf0\x9d\x84\x9e", "\xef\xbf\xbd",
                              "\xed\x9f\xbf", "\xee\x80\x80", "\xf4\x8f\xbf\xbf", "\xc2\x80", "\xe0\xa0\x80", "\xf0\x90\x80\x80"}) {
    EXPECT_TRUE(is_valid_utf8(s)) << s;
    EXPECT_EQ(utf8_replaced(s), s);
  }
}

TEST(Utf8, InvalidBytesOverlongFormsSurrogatesAndBeyondTheLastCodePoint) {
  for (const std::string s : {"\xff", "\x80", "\xc0\x80", "\xc1\xbf", "\xe0\x9f\xbf", "\xed\xa0\x80", "\xf0\x8f\xbf\xbf",
                              "\xf4\x90\x80\x80", "\xf5\x80\x80\x80", "\xe2\x82", "\xc3", "a\xc3(b"}) {
    EXPECT_FALSE(is_valid_utf8(s)) << s;
    EXPECT_TRUE(is_valid_utf8(utf8_replaced(s))) << s;
  }
}

TEST(Utf8, EachByteThatStartsNoSequenceBecomesTheReplacementCharacter) {
  const std::string r = "\xef\xbf\xbd";
  EXPECT_EQ(utf8_replaced("v\xff.csv"), "v" + r + ".csv");
  EXPECT_EQ(utf8_replaced("a\xe2\x82"), "a" + r + r);
  EXPECT_EQ(utf8_replaced("\xed\xa0\x80x"), r + r + r + "x");
  EXPECT_EQ(utf8_replaced("caf\xc3\xa9\xc3"), "caf\xc3\xa9" + r);
}

}  // namespace
}  // namespace garrt::io
