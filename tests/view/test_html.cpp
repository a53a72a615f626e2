// garrt::view::write_html: one page, the data readable back, nothing able to end a script early.

#include <gtest/gtest.h>

#include <sstream>

#include "garrt/error.hpp"
#include "garrt/view/html.hpp"

namespace {

// "<!--<script>" in any string put the tokenizer in the double-escaped state: "</script>" no longer
// closed the data block and the page came out blank.
const nlohmann::json kData = {{"format", "garrt-view"}, {"version", 1}, {"title", "a <b> & \"c\""},
                              {"note", "</script><script>alert(1)</script>"}, {"name", "<!--<script>"}};

std::string page(const nlohmann::json& data, const std::string& script) {
  std::ostringstream os;
  garrt::view::write_html(os, data, script);
  return os.str();
}

TEST(WriteHtml, TheEmbeddedDataParsesBackUnchanged) {
  const std::string html = page(kData, "console.log(1)");
  const std::string open = "<script type=\"application/json\" id=\"garrt-data\">";
  const auto a = html.find(open);
  ASSERT_NE(a, std::string::npos);
  const auto b = html.find("</script>", a);
  const std::string json = html.substr(a + open.size(), b - a - open.size());
  EXPECT_EQ(nlohmann::json::parse(json), kData);
  EXPECT_EQ(json.find('<'), std::string::npos);  // no "</", "<!--" or "<script" in any form
  EXPECT_NE(html.find("<title>a &lt;b&gt; &amp; &quot;c&quot;</title>"), std::string::npos);
  EXPECT_NE(html.find("<script>console.log(1)</script>"), std::string::npos);
  EXPECT_EQ(html.rfind("</html>\n"), html.size() - 8);
}

TEST(WriteHtml, RefusesAScriptThatEndsItselfAndForeignData) {
  EXPECT_THROW(page(kData, "x='</SCRIPT>'"), garrt::InvalidArgument);
  EXPECT_THROW(page(nlohmann::json{{"format", "other"}}, "x"), garrt::InvalidArgument);
}

}  // namespace
