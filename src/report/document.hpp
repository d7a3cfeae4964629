// A small document model (headings, paragraphs, tables, figures) rendered
// to Markdown and to a self-contained HTML page. Inline text may use
// `code` spans and **bold**, nothing else.
#ifndef BODYSCHEMA_SRC_REPORT_DOCUMENT_HPP_
#define BODYSCHEMA_SRC_REPORT_DOCUMENT_HPP_

#include <string>
#include <vector>

namespace bodyschema::report {

class Document {
 public:
  void Heading(int level, std::string text);
  void Paragraph(std::string text);
  void Table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows);
  // A PNG `image` (a file name in the report folder, an SVG of the same stem
  // beside it) with its caption.
  void Figure(std::string image, std::string caption);

  std::string Markdown() const;
  // The PNG figures are read from `directory` and embedded as base64, so the
  // page stands alone; a missing image throws std::runtime_error.
  std::string Html(const std::string& directory, const std::string& title) const;

 private:
  struct Block {
    enum Kind { kHeading, kParagraph, kTable, kFigure };
    Kind kind = kParagraph;
    int level = 0;
    std::string text;  // heading, paragraph, or figure caption
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    std::string image;
  };
  std::vector<Block> blocks_;
};

// Helpers of the renderers, exposed for their tests.
std::string HtmlEscape(const std::string& text);        // & < > " ' (EscapeXml)
std::string InlineHtml(const std::string& text);        // escaped, `code` and **bold** tagged
std::string EscapeTablePipes(const std::string& cell);  // | -> \| in a Markdown cell
std::string Base64(const std::string& bytes);           // RFC 4648, with padding

// "0.123": the report's fixed-point numbers (three decimals unless told).
std::string Fixed(double value, int decimals = 3);

}  // namespace bodyschema::report

#endif  // BODYSCHEMA_SRC_REPORT_DOCUMENT_HPP_
