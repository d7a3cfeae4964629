#include "report/document.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "bodyschema/format.hpp"

namespace bodyschema::report {
namespace {

std::string Join(const std::vector<std::string>& parts, const std::string& separator) {
  std::string out;
  for (size_t k = 0; k < parts.size(); ++k) out += (k ? separator : "") + parts[k];
  return out;
}

std::vector<std::string> EscapePipes(std::vector<std::string> cells) {
  for (std::string& cell : cells) cell = EscapeTablePipes(cell);
  return cells;
}

}  // namespace

void Document::Heading(int level, std::string text) {
  Block b;
  b.kind = Block::kHeading;
  b.level = level;
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
}

void Document::Paragraph(std::string text) {
  Block b;
  b.text = std::move(text);
  blocks_.push_back(std::move(b));
}

void Document::Table(std::vector<std::string> header, std::vector<std::vector<std::string>> rows) {
  Block b;
  b.kind = Block::kTable;
  b.header = std::move(header);
  b.rows = std::move(rows);
  blocks_.push_back(std::move(b));
}

void Document::Figure(std::string image, std::string caption) {
  Block b;
  b.kind = Block::kFigure;
  b.image = std::move(image);
  b.text = std::move(caption);
  blocks_.push_back(std::move(b));
}

std::string Document::Markdown() const {
  std::ostringstream out;
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Block::kHeading:
        out << std::string(b.level, '#') << ' ' << b.text << "\n\n";
        break;
      case Block::kParagraph:
        out << b.text << "\n\n";
        break;
      case Block::kTable:
        out << "| " << Join(EscapePipes(b.header), " | ") << " |\n|";
        for (size_t k = 0; k < b.header.size(); ++k) out << "---|";
        out << "\n";
        for (const auto& row : b.rows) out << "| " << Join(EscapePipes(row), " | ") << " |\n";
        out << "\n";
        break;
      case Block::kFigure: {
        const std::string svg = std::filesystem::path(b.image).replace_extension(".svg").string();
        out << "![" << b.image << "](" << b.image << ")\n\n*" << b.text << "* (SVG: [" << svg
            << "](" << svg << "))\n\n";
        break;
      }
    }
  }
  return out.str();
}

std::string Document::Html(const std::string& directory, const std::string& title) const {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>"
      << HtmlEscape(title) << "</title>\n<style>body{font-family:sans-serif;max-width:72em;"
      << "margin:2em auto;padding:0 1em;line-height:1.45}table{border-collapse:collapse;"
      << "margin:1em 0}td,th{border:1px solid #bbb;padding:.25em .6em;text-align:left}"
      << "th{background:#eee}img{max-width:100%}figure{margin:1.5em 0}figcaption{"
      << "font-style:italic}code{background:#f3f3f3;padding:0 .2em}</style></head><body>\n";
  for (const Block& b : blocks_) {
    switch (b.kind) {
      case Block::kHeading:
        out << "<h" << b.level << ">" << InlineHtml(b.text) << "</h" << b.level << ">\n";
        break;
      case Block::kParagraph:
        out << "<p>" << InlineHtml(b.text) << "</p>\n";
        break;
      case Block::kTable:
        out << "<table><tr>";
        for (const auto& h : b.header) out << "<th>" << InlineHtml(h) << "</th>";
        out << "</tr>\n";
        for (const auto& row : b.rows) {
          out << "<tr>";
          for (const auto& cell : row) out << "<td>" << InlineHtml(cell) << "</td>";
          out << "</tr>\n";
        }
        out << "</table>\n";
        break;
      case Block::kFigure: {
        const std::filesystem::path path = std::filesystem::path(directory) / b.image;
        std::ifstream in(path, std::ios::binary);
        if (!in) throw std::runtime_error(path.string() + ": cannot read the figure");
        std::stringstream bytes;
        bytes << in.rdbuf();
        out << "<figure><img alt=\"" << HtmlEscape(b.image) << "\" src=\"data:image/png;base64,"
            << Base64(bytes.str()) << "\"><figcaption>" << InlineHtml(b.text)
            << "</figcaption></figure>\n";
        break;
      }
    }
  }
  out << "</body></html>\n";
  return out.str();
}

std::string HtmlEscape(const std::string& text) { return EscapeXml(text); }

std::string InlineHtml(const std::string& text) {
  const std::string escaped = HtmlEscape(text);
  std::string out;
  bool code = false, bold = false;
  for (size_t k = 0; k < escaped.size(); ++k) {
    if (escaped[k] == '`') {
      out += code ? "</code>" : "<code>";
      code = !code;
    } else if (!code && escaped.compare(k, 2, "**") == 0) {
      out += bold ? "</b>" : "<b>";
      bold = !bold;
      ++k;
    } else {
      out += escaped[k];
    }
  }
  // an unclosed span is closed, so the page stays well-formed
  if (code) out += "</code>";
  if (bold) out += "</b>";
  return out;
}

std::string EscapeTablePipes(const std::string& cell) {
  std::string out = cell;
  for (size_t at = 0; (at = out.find('|', at)) != std::string::npos; at += 2) out.replace(at, 1, "\\|");
  return out;
}

std::string Base64(const std::string& bytes) {
  static const char* kTable = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  size_t k = 0;
  auto byte = [&](size_t i) { return static_cast<unsigned>(static_cast<unsigned char>(bytes[i])); };
  for (; k + 2 < bytes.size(); k += 3) {
    const unsigned v = (byte(k) << 16) | (byte(k + 1) << 8) | byte(k + 2);
    out += {kTable[v >> 18], kTable[(v >> 12) & 63], kTable[(v >> 6) & 63], kTable[v & 63]};
  }
  if (k + 1 == bytes.size()) {
    const unsigned v = byte(k) << 16;
    out += {kTable[v >> 18], kTable[(v >> 12) & 63], '=', '='};
  } else if (k + 2 == bytes.size()) {
    const unsigned v = (byte(k) << 16) | (byte(k + 1) << 8);
    out += {kTable[v >> 18], kTable[(v >> 12) & 63], kTable[(v >> 6) & 63], '='};
  }
  return out;
}

std::string Fixed(double value, int decimals) {
  std::ostringstream out;
  out.setf(std::ios::fixed);
  out.precision(decimals);
  out << (std::abs(value) < 0.5 * std::pow(10.0, -decimals) ? 0.0 : value);
  return out.str();
}

}  // namespace bodyschema::report
