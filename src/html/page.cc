#include "lavender/html/page.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

#include "lavender/common/error.h"
#include "lavender/html/text.h"
#include "lavender/io/files.h"

namespace lavender::html {
namespace {

constexpr std::string_view kStyle = R"(
body { font-family: system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: #1d2330;
       background: #fff; max-width: 1280px; margin: 0 auto; padding: 0.5em 1.5em 2em; line-height: 1.4; }
h1 { font-size: 1.6em; margin: 0.6em 0 0.3em; color: #4b2e83; }
h2 { font-size: 1.3em; margin: 1.4em 0 0.4em; border-bottom: 2px solid #d9cdee; padding-bottom: 0.15em; }
h3 { font-size: 1.12em; margin: 1.2em 0 0.3em; }
h4, h5, h6 { font-size: 1em; margin: 1em 0 0.3em; }
section.mark-bad > :is(h2, h3, h4, h5, h6) { color: #a4161a; }
section.mark-good > :is(h2, h3, h4, h5, h6) { color: #1b6b2a; }
section.mark-changed > :is(h2, h3, h4, h5, h6) { color: #8a6100; }
section section { border-left: 3px solid #e6e0f0; padding-left: 0.9em; }
section.mark-bad { border-left-color: #e5989b; }
nav ul { columns: 3 14em; padding-left: 1.2em; margin: 0.3em 0 1em; }
table { border-collapse: collapse; margin: 0.4em 0 0.3em; font-size: 0.92em; }
th, td { border: 1px solid #c9c9d6; padding: 0.2em 0.55em; text-align: left; vertical-align: top; }
th { background: #efebf6; }
.num { text-align: right; font-variant-numeric: tabular-nums; }
tr.mark-good > td, td.mark-good, .swatch.mark-good { background: #dcf3df; }
tr.mark-changed > td, td.mark-changed, .swatch.mark-changed { background: #fff1c2; }
tr.mark-bad > td, td.mark-bad, .swatch.mark-bad { background: #f9d6d5; }
.swatch { display: inline-block; width: 0.9em; height: 0.9em; border: 1px solid #999; vertical-align: middle;
          margin: 0 0.25em 0 0.8em; }
p.caption, p.legend { font-size: 0.85em; color: #555; margin: 0.1em 0 1em; }
dl.facts { display: grid; grid-template-columns: max-content auto; gap: 0.15em 1em; margin: 0.4em 0 0.8em; }
dl.facts dt { font-weight: 600; color: #444; }
dl.facts dd { margin: 0; overflow-wrap: anywhere; }
figure { margin: 0.5em 0 1em; }
figure img, figure video { max-width: 100%; height: auto; border: 1px solid #ddd; }
figcaption { font-size: 0.85em; color: #555; }
pre { background: #f5f5f8; padding: 0.5em 0.8em; overflow-x: auto; white-space: pre-wrap; overflow-wrap: anywhere; }
footer { margin-top: 2.5em; font-size: 0.8em; color: #777; border-top: 1px solid #ddd; padding-top: 0.4em; }
)";

const char* mark_class(Mark m) {
  switch (m) {
    case Mark::kGood: return "mark-good";
    case Mark::kChanged: return "mark-changed";
    case Mark::kBad: return "mark-bad";
    case Mark::kNone: break;
  }
  return "";
}

std::string class_attribute(std::string classes) {
  return classes.empty() ? "" : " class=\"" + classes + "\"";
}

std::string join_classes(std::string a, const std::string& b) {
  if (a.empty()) return b;
  if (!b.empty()) a += " " + b;
  return a;
}

// An anchor from a title: letters, digits, '-' and '_' kept, the rest '-'.
std::string anchor_of(const std::string& text) {
  std::string id;
  for (const char c : text) {
    const auto b = static_cast<unsigned char>(c);
    id += std::isalnum(b) != 0 || c == '-' || c == '_' ? c : '-';
  }
  return id.empty() ? "section" : id;
}

std::string tag(const char* name, std::string_view text, const std::string& classes = "") {
  return std::string("<") + name + class_attribute(classes) + ">" + escape(text) + "</" + name + ">\n";
}

// The MIME type of picture bytes, from their signature; "" when neither PNG nor JPEG.
std::string_view picture_type(std::string_view bytes) {
  if (bytes.substr(0, 8) == std::string_view("\x89PNG\r\n\x1a\n", 8)) return "image/png";
  if (bytes.substr(0, 3) == "\xFF\xD8\xFF") return "image/jpeg";
  return "";
}

// Splits a Markdown table row into its cells ("\|" is a '|' in a cell).
std::vector<std::string> markdown_cells(std::string_view line) {
  std::vector<std::string> cells;
  std::string cell;
  std::size_t i = line.find('|') + 1;
  for (; i < line.size(); ++i) {
    if (line[i] == '\\' && i + 1 < line.size() && line[i + 1] == '|') {
      cell += '|';
      ++i;
    } else if (line[i] == '|') {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  const auto trim = [](std::string& s) {
    const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
    s = a == std::string::npos ? "" : s.substr(a, b - a + 1);
  };
  if (const std::string rest = cell; rest.find_first_not_of(' ') != std::string::npos) cells.push_back(rest);
  for (std::string& c : cells) trim(c);
  return cells;
}

bool is_alignment_row(const std::vector<std::string>& cells) {
  if (cells.empty()) return false;
  for (const std::string& c : cells) {
    if (c.empty() || c.find_first_not_of(":-") != std::string::npos || c.find('-') == std::string::npos) return false;
  }
  return true;
}

}  // namespace

Table& Table::numeric(std::vector<std::size_t> columns) {
  numeric_.assign(header_.size(), false);
  for (const std::size_t c : columns) {
    if (c >= header_.size()) throw std::invalid_argument("html::Table::numeric: no column " + std::to_string(c));
    numeric_[c] = true;
  }
  return *this;
}

Table& Table::row(std::vector<Cell> cells, Mark mark, std::string anchor) {
  if (cells.size() > header_.size()) {
    throw std::invalid_argument("html::Table::row: " + std::to_string(cells.size()) + " cells for " +
                                std::to_string(header_.size()) + " columns");
  }
  cells.resize(header_.size());
  rows_.push_back({std::move(cells), mark, std::move(anchor)});
  return *this;
}

Table& Table::caption(std::string text) {
  caption_ = std::move(text);
  return *this;
}

Table& Table::legend(Mark mark, std::string meaning) {
  legend_[mark] = std::move(meaning);
  return *this;
}

std::string Table::render() const {
  const auto num = [&](std::size_t c) { return c < numeric_.size() && numeric_[c] ? std::string("num") : ""; };
  std::string out = "<table>\n<thead><tr>";
  for (std::size_t c = 0; c < header_.size(); ++c) out += "<th" + class_attribute(num(c)) + ">" + escape(header_[c]) + "</th>";
  out += "</tr></thead>\n<tbody>\n";
  std::set<Mark> used;
  for (const Row& r : rows_) {
    used.insert(r.mark);
    out += "<tr" + class_attribute(mark_class(r.mark)) + (r.anchor.empty() ? "" : " id=\"" + escape(r.anchor) + "\"") + ">";
    for (std::size_t c = 0; c < r.cells.size(); ++c) {
      const Cell& cell = r.cells[c];
      used.insert(cell.mark);
      out += "<td" + class_attribute(join_classes(num(c), mark_class(cell.mark))) + ">";
      out += cell.href.empty() ? escape(cell.text) : "<a href=\"" + escape(cell.href) + "\">" + escape(cell.text) + "</a>";
      out += "</td>";
    }
    out += "</tr>\n";
  }
  out += "</tbody>\n</table>\n";
  if (!caption_.empty()) out += tag("p", caption_, "caption");
  used.erase(Mark::kNone);
  if (!used.empty()) {
    const std::map<Mark, std::string> meaning = {{Mark::kGood, "better"}, {Mark::kChanged, "changed"}, {Mark::kBad, "worse or failed"}};
    out += "<p class=\"legend\">";
    for (const Mark m : used) {
      const auto it = legend_.find(m);
      out += "<span class=\"swatch " + std::string(mark_class(m)) + "\"></span>" +
             escape(it != legend_.end() ? it->second : meaning.at(m));
    }
    out += "</p>\n";
  }
  return out;
}

Section::Section(std::string title, std::string id, int level, std::shared_ptr<Ids> ids)
    : title_(std::move(title)), level_(level), ids_(std::move(ids)) {
  const std::string base = anchor_of(id.empty() ? title_ : id);
  id_ = base;
  for (int n = 2; !ids_->insert(id_).second; ++n) id_ = base + "-" + std::to_string(n);
}

Section& Section::paragraph(std::string_view text) {
  blocks_.emplace_back(tag("p", text));
  return *this;
}

Section& Section::preformatted(std::string_view text) {
  blocks_.emplace_back(tag("pre", text));
  return *this;
}

Section& Section::facts(const std::vector<std::pair<std::string, std::string>>& facts) {
  std::string out = "<dl class=\"facts\">\n";
  for (const auto& [name, value] : facts) out += "<dt>" + escape(name) + "</dt><dd>" + escape(value) + "</dd>\n";
  blocks_.emplace_back(out + "</dl>\n");
  return *this;
}

Section& Section::table(const Table& table) {
  blocks_.emplace_back(table.render());
  return *this;
}

Section& Section::link(std::string_view href, std::string_view text) {
  blocks_.emplace_back("<p><a href=\"" + escape(href) + "\">" + escape(text) + "</a></p>\n");
  return *this;
}

Section& Section::image(const cv::Mat& bgr, std::string_view caption) {
  if (bgr.empty() || bgr.depth() != CV_8U || (bgr.channels() != 3 && bgr.channels() != 1)) {
    throw std::invalid_argument("html::Section::image: needs a non-empty CV_8UC3 or CV_8UC1 picture");
  }
  std::vector<unsigned char> png;
  if (!cv::imencode(".png", bgr, png)) throw std::runtime_error("html::Section::image: PNG encoding failed");
  return image_bytes(std::string_view(reinterpret_cast<const char*>(png.data()), png.size()), caption);
}

Section& Section::image_bytes(std::string_view bytes, std::string_view caption) {
  const std::string_view type = picture_type(bytes);
  if (type.empty()) throw std::invalid_argument("html::Section::image_bytes: neither PNG nor JPEG");
  std::string out = "<figure><img src=\"" + data_uri(type, bytes) + "\" alt=\"" + escape(caption) + "\">";
  if (!caption.empty()) out += "<figcaption>" + escape(caption) + "</figcaption>";
  blocks_.emplace_back(out + "</figure>\n");
  return *this;
}

Section& Section::image_file(const std::filesystem::path& file, std::string_view caption) {
  const std::string bytes = io::read_file(file, "picture");
  if (picture_type(bytes).empty()) throw InputError(file.string() + ": neither a PNG nor a JPEG picture");
  return image_bytes(bytes, caption);
}

Section& Section::video(std::string_view src, std::string_view caption) {
  std::string out = "<figure><video controls preload=\"metadata\" src=\"" + escape(src) + "\"></video>";
  out += "<figcaption>" + escape(caption) + (caption.empty() ? "" : " — ") + "<a href=\"" + escape(src) +
         "\">" + escape(src) + "</a></figcaption>";
  blocks_.emplace_back(out + "</figure>\n");
  return *this;
}

Section& Section::markdown(std::string_view text) {
  std::vector<std::string_view> lines;
  for (std::size_t start = 0; start <= text.size();) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    start = end + 1;
  }
  std::string out, paragraph;
  const auto end_paragraph = [&] {
    if (!paragraph.empty()) out += tag("p", paragraph);
    paragraph.clear();
  };
  int first_heading = 0;  // the Markdown level that becomes this section's next level
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const std::string_view line = lines[i];
    const std::size_t hashes = line.find_first_not_of('#');
    if (hashes > 0 && hashes != std::string_view::npos && line[hashes] == ' ') {
      end_paragraph();
      if (first_heading == 0) first_heading = static_cast<int>(hashes);
      const int level = std::clamp(level_ + 1 + static_cast<int>(hashes) - first_heading, level_ + 1, 6);
      const std::string h = "h" + std::to_string(level);
      out += tag(h.c_str(), line.substr(hashes + 1));
    } else if (line.starts_with('|')) {
      end_paragraph();
      const std::vector<std::string> header = markdown_cells(line);
      std::vector<std::size_t> right;
      std::size_t k = i + 1;
      if (k < lines.size() && lines[k].starts_with('|') && is_alignment_row(markdown_cells(lines[k]))) {
        const std::vector<std::string> align = markdown_cells(lines[k]);
        for (std::size_t c = 0; c < align.size() && c < header.size(); ++c) {
          if (align[c].back() == ':' && align[c].front() != ':') right.push_back(c);
        }
        ++k;
      }
      Table t(header);
      t.numeric(right);
      for (; k < lines.size() && lines[k].starts_with('|'); ++k) {
        std::vector<std::string> cells = markdown_cells(lines[k]);
        cells.resize(std::min(cells.size(), header.size()));
        t.row(std::vector<Cell>(cells.begin(), cells.end()));
      }
      out += t.render();
      i = k - 1;
    } else if (line.find_first_not_of(' ') == std::string_view::npos) {
      end_paragraph();
    } else {
      if (!paragraph.empty()) paragraph += ' ';
      paragraph.append(line);
    }
  }
  end_paragraph();
  blocks_.emplace_back(out);
  return *this;
}

Section& Section::mark(Mark mark) {
  mark_ = mark;
  return *this;
}

Section& Section::section(std::string title, std::string id) {
  auto child = std::unique_ptr<Section>(new Section(std::move(title), std::move(id), std::min(level_ + 1, 6), ids_));
  Section& ref = *child;
  blocks_.emplace_back(std::move(child));
  return ref;
}

std::string Section::render() const {
  std::string out;
  if (!title_.empty()) {
    out += "<section id=\"" + escape(id_) + "\"" + class_attribute(mark_class(mark_)) + ">\n";
    const std::string h = "h" + std::to_string(level_);
    out += tag(h.c_str(), title_);
  }
  for (const auto& block : blocks_) {
    if (const auto* html = std::get_if<std::string>(&block)) {
      out += *html;
    } else {
      out += std::get<std::unique_ptr<Section>>(block)->render();
    }
  }
  if (!title_.empty()) out += "</section>\n";
  return out;
}

Page::Page(std::string title)
    : title_(std::move(title)), ids_(std::make_shared<Section::Ids>()),
      lead_(new Section("", "lead", 1, ids_)) {}

Section& Page::section(std::string title, std::string id) {
  sections_.push_back(std::unique_ptr<Section>(new Section(std::move(title), std::move(id), 2, ids_)));
  return *sections_.back();
}

Page& Page::footer(std::string text) {
  footer_ = std::move(text);
  return *this;
}

std::string Page::render() const {
  std::string out = "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  out += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  // Nothing from elsewhere: no script, no fetch, pictures only from data URIs, videos beside the page.
  out += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; style-src 'unsafe-inline'; "
         "img-src data:; media-src * file:\">\n";
  out += "<title>" + escape(title_) + "</title>\n<style>" + std::string(kStyle) + "</style>\n</head>\n<body>\n";
  out += "<header>\n" + tag("h1", title_) + lead_->render() + "</header>\n";
  if (sections_.size() > 1) {
    out += "<nav><ul>\n";
    for (const auto& s : sections_) out += "<li><a href=\"#" + escape(s->id()) + "\">" + escape(s->title()) + "</a></li>\n";
    out += "</ul></nav>\n";
  }
  out += "<main>\n";
  for (const auto& s : sections_) out += s->render();
  out += "</main>\n";
  if (!footer_.empty()) out += "<footer>" + escape(footer_) + "</footer>\n";
  return out + "</body>\n</html>\n";
}

void Page::write(const std::filesystem::path& file) const { io::write_file_atomic(file, render()); }

}  // namespace lavender::html
