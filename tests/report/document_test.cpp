// The document model's two renderings.
#include "report/document.hpp"

#include <gtest/gtest.h>

#include "support/run_command.hpp"

namespace bodyschema::report {
namespace {

TEST(Base64, MatchesTheRfc4648Vectors) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foob"), "Zm9vYg==");
  EXPECT_EQ(Base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Base64(std::string("\xff\x00\x80", 3)), "/wCA");
}

TEST(InlineHtml, EscapesThenTagsCodeAndBold) {
  EXPECT_EQ(HtmlEscape("a<b & \"c\">"), "a&lt;b &amp; &quot;c&quot;&gt;");
  EXPECT_EQ(InlineHtml("**Agrees**: `x < y`"), "<b>Agrees</b>: <code>x &lt; y</code>");
  EXPECT_EQ(InlineHtml("`a**b`"), "<code>a**b</code>");  // no bold inside code
  EXPECT_EQ(InlineHtml("**open"), "<b>open</b>");        // closed at the end
}

TEST(Document, MarkdownRendersEachKindOfBlock) {
  Document doc;
  doc.Heading(2, "Errors");
  doc.Paragraph("Some text.");
  doc.Table({"a", "b|c"}, {{"1", "x | y"}});
  doc.Figure("fig6.png", "Fig. 6");
  EXPECT_EQ(doc.Markdown(),
            "## Errors\n\nSome text.\n\n| a | b\\|c |\n|---|---|\n| 1 | x \\| y |\n\n"
            "![fig6.png](fig6.png)\n\n*Fig. 6* (SVG: [fig6.svg](fig6.svg))\n\n");
}

TEST(Document, HtmlEmbedsFiguresAndStandsAlone) {
  testing::TempDir dir;
  testing::WriteFile(dir / "fig.png", "foobar");
  Document doc;
  doc.Heading(1, "T <1>");
  doc.Table({"h"}, {{"**v**"}});
  doc.Figure("fig.png", "caption");
  const std::string html = doc.Html(dir.path().string(), "title & co");
  EXPECT_NE(html.find("<title>title &amp; co</title>"), std::string::npos);
  EXPECT_NE(html.find("<h1>T &lt;1&gt;</h1>"), std::string::npos);
  EXPECT_NE(html.find("<td><b>v</b></td>"), std::string::npos);
  EXPECT_NE(html.find("src=\"data:image/png;base64,Zm9vYmFy\""), std::string::npos);
  EXPECT_NE(html.find("<figcaption>caption</figcaption>"), std::string::npos);
  EXPECT_EQ(html.rfind("</body></html>\n"), html.size() - 15);
  Document missing;
  missing.Figure("nope.png", "x");
  EXPECT_THROW(missing.Html(dir.path().string(), "t"), std::runtime_error);
}

}  // namespace
}  // namespace bodyschema::report
