// One self-contained HTML page: a title, a lead, sections of paragraphs,
// facts, tables, pictures and videos, rendered to one file that opens from
// disk with nothing else: pictures are inlined as data URIs, the style sheet
// is in the page, there is no script and nothing from the network. The
// results report (results_report.h) is one; a command that compares results
// (regress, compare) builds its own, for example:
//
//   html::Page page("compare: paper vs robust");
//   page.lead().facts({{"base", base.string()}, {"candidate", candidate.string()}});
//   html::Table t({"run", "base RMSE [m]", "candidate RMSE [m]", "change"});
//   t.numeric({1, 2, 3});
//   t.row({"run_00_seed_1", "0.042", "0.051", "+0.009"}, html::Mark::kBad);
//   t.row({"run_01_seed_2", "0.040", "0.040", "0"});
//   html::Section& s = page.section("Runs");
//   s.table(t).image(picture_bgr, "candidate against base");
//   page.write(out / "compare.html");
//
// All text given to these calls is plain text and is escaped (text.h):
// names, reasons and values read from result files cannot change the page.
// Links (href, video src) are given as URLs; path_url() makes one from a
// relative path.
//
// Not thread-safe; a Section is owned by its Page (or its parent Section)
// and the references these calls return stay valid as long as the Page.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <opencv2/core.hpp>

namespace lavender::html {

// How a row, a cell or a section stands out. kGood: better (green), kChanged:
// different, neither better nor worse (yellow), kBad: worse, regressed or
// failed (red). The page explains the colours under each table that uses them.
enum class Mark { kNone, kGood, kChanged, kBad };

// One table cell: its text, optionally a link and a mark of its own.
struct Cell {
  Cell(std::string text = "") : text(std::move(text)) {}  // NOLINT: cells from strings
  Cell(const char* text) : text(text) {}                  // NOLINT
  Cell(std::string text, std::string href, Mark mark = Mark::kNone)
      : text(std::move(text)), href(std::move(href)), mark(mark) {}
  std::string text;
  std::string href;        // a URL (path_url(), "#anchor"); "" for none
  Mark mark = Mark::kNone;
};

class Table {
 public:
  explicit Table(std::vector<std::string> header) : header_(std::move(header)) {}

  // Columns (from 0) whose cells are numbers: right-aligned, tabular digits.
  Table& numeric(std::vector<std::size_t> columns);
  // A row; fewer cells than columns are filled with empty ones, more throw
  // std::invalid_argument. `anchor`: an id for links to the row ("" none).
  Table& row(std::vector<Cell> cells, Mark mark = Mark::kNone, std::string anchor = "");
  // A line under the table (a note, the source of the figures).
  Table& caption(std::string text);
  // What a mark means in this table, for the line under it that explains the
  // colours used (default: kGood "better", kChanged "changed", kBad "worse
  // or failed").
  Table& legend(Mark mark, std::string meaning);

  std::size_t rows() const { return rows_.size(); }
  std::string render() const;

 private:
  struct Row {
    std::vector<Cell> cells;
    Mark mark;
    std::string anchor;
  };
  std::vector<std::string> header_;
  std::vector<bool> numeric_;
  std::vector<Row> rows_;
  std::string caption_;
  std::map<Mark, std::string> legend_;
};

class Section {
 public:
  Section(const Section&) = delete;
  Section& operator=(const Section&) = delete;

  Section& paragraph(std::string_view text);
  // Preformatted text in a monospace font (a command line, an error log).
  Section& preformatted(std::string_view text);
  // Name / value lines (a definition list).
  Section& facts(const std::vector<std::pair<std::string, std::string>>& facts);
  Section& table(const Table& table);
  Section& link(std::string_view href, std::string_view text);
  // A picture, inlined: from a CV_8UC3 BGR (or CV_8UC1) cv::Mat as PNG, from
  // PNG or JPEG bytes, or from a PNG or JPEG file. std::invalid_argument for
  // an empty Mat, other types, or bytes that are neither; InputError (as
  // io::read_file) for a file that cannot be read.
  Section& image(const cv::Mat& bgr, std::string_view caption);
  Section& image_bytes(std::string_view bytes, std::string_view caption);
  Section& image_file(const std::filesystem::path& file, std::string_view caption);
  // A video by its URL, usually relative to the page (not inlined: a video
  // stays a file beside the page).
  Section& video(std::string_view src, std::string_view caption);
  // Markdown as the project's tables write it (table.md): '#' headings, pipe
  // tables (a header row, an alignment row of ---, ---:, :---:, then rows;
  // "\|" is a '|' in a cell) and paragraphs. Nothing else is interpreted:
  // the text stays text.
  Section& markdown(std::string_view text);
  // The section's heading stands out (a failed run).
  Section& mark(Mark mark);
  // A section inside this one, one heading level down (at most h6).
  Section& section(std::string title, std::string id = "");

  const std::string& title() const { return title_; }
  const std::string& id() const { return id_; }
  std::string render() const;

 private:
  friend class Page;
  using Ids = std::set<std::string>;  // the page's anchors, each once
  Section(std::string title, std::string id, int level, std::shared_ptr<Ids> ids);

  std::string title_, id_;
  int level_;
  std::shared_ptr<Ids> ids_;
  Mark mark_ = Mark::kNone;
  std::vector<std::variant<std::string, std::unique_ptr<Section>>> blocks_;  // HTML or a section
};

class Page {
 public:
  explicit Page(std::string title);

  // What comes under the title, before the contents (what was run, by whom).
  Section& lead() { return *lead_; }
  // A top-level section. `id` is its anchor, for links "#id" (made of the
  // title when empty; of either, letters, digits, '-' and '_' are kept, the
  // rest become '-', and one the page has already gets "-2", "-3"...: see
  // Section::id()). The page lists its top-level sections at its start.
  Section& section(std::string title, std::string id = "");
  // A line at the page's end (the program that made it).
  Page& footer(std::string text);

  std::string render() const;
  // render() into `file`, atomically (io::write_file_atomic).
  void write(const std::filesystem::path& file) const;

 private:
  std::string title_, footer_;
  std::shared_ptr<Section::Ids> ids_;
  std::unique_ptr<Section> lead_;
  std::vector<std::unique_ptr<Section>> sections_;
};

}  // namespace lavender::html
