// html::Page: a self-contained page (no script, nothing from elsewhere),
// text escaped everywhere, tables with marks, pictures that decode back,
// Markdown tables as the results write them.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "lavender/common/error.h"
#include "lavender/html/page.h"

namespace lavender::html {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

// Base64 back to bytes, for checking what a page inlined.
std::string unbase64(std::string_view text) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int count = 0;
  for (const char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<unsigned>(kAlphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out += static_cast<char>((bits >> count) & 0xFF);
    }
  }
  return out;
}

// The bytes of the page's n-th data URI of `type`.
std::string inlined(const std::string& page, const std::string& type, std::size_t n = 0) {
  const std::string prefix = "data:" + type + ";base64,";
  std::size_t at = page.find(prefix);
  for (; n > 0 && at != std::string::npos; --n) at = page.find(prefix, at + 1);
  if (at == std::string::npos) return "";
  at += prefix.size();
  return unbase64(page.substr(at, page.find('"', at) - at));
}

TEST(Page, IsOneDocumentWithItsStyleAndNothingFromElsewhere) {
  Page page("a <title> & more");
  page.lead().paragraph("lead");
  page.section("One").paragraph("first");
  page.footer("made by a test");
  const std::string html = page.render();
  EXPECT_TRUE(html.starts_with("<!DOCTYPE html>\n<html lang=\"en\">"));
  EXPECT_THAT(html, HasSubstr("<meta charset=\"utf-8\">"));
  EXPECT_THAT(html, HasSubstr("<title>a &lt;title&gt; &amp; more</title>"));
  EXPECT_THAT(html, HasSubstr("<h1>a &lt;title&gt; &amp; more</h1>"));
  EXPECT_THAT(html, HasSubstr("<style>"));
  EXPECT_THAT(html, HasSubstr("Content-Security-Policy"));
  EXPECT_THAT(html, HasSubstr("<footer>made by a test</footer>"));
  for (const char* outside : {"<script", "http://", "https://", "<link", "@import", "url("}) {
    EXPECT_THAT(html, Not(HasSubstr(outside))) << outside;
  }
  EXPECT_TRUE(html.ends_with("</html>\n"));
}

TEST(Page, ListsItsSectionsWithUniqueAnchors) {
  Page page("p");
  Section& a = page.section("Runs & tables");
  Section& b = page.section("Runs & tables");
  Section& c = page.section("x", "run-<1>");
  Section& inner = a.section("Runs & tables");
  EXPECT_EQ(a.id(), "Runs---tables");
  EXPECT_EQ(b.id(), "Runs---tables-2");
  EXPECT_EQ(c.id(), "run--1-");
  EXPECT_EQ(inner.id(), "Runs---tables-3");
  const std::string html = page.render();
  EXPECT_THAT(html, HasSubstr("<li><a href=\"#Runs---tables-2\">Runs &amp; tables</a></li>"));
  EXPECT_THAT(html, HasSubstr("<section id=\"Runs---tables-3\">\n<h3>Runs &amp; tables</h3>"));
}

TEST(Page, EscapesEveryTextItIsGiven) {
  const std::string evil = "<img src=x onerror=alert(1)>\"'&";
  const std::string escaped = "&lt;img src=x onerror=alert(1)&gt;&quot;&#39;&amp;";
  Page page(evil);
  Section& s = page.section(evil, evil);
  s.paragraph(evil).preformatted(evil).facts({{evil, evil}}).link(evil, evil).video(evil, evil);
  s.markdown("# " + evil + "\n\n| " + evil + " |\n| --- |\n| " + evil + " |\n\n" + evil + "\n");
  Table t({evil});
  t.row({Cell(evil, evil, Mark::kBad)}, Mark::kNone, evil).caption(evil).legend(Mark::kBad, evil);
  s.table(t).mark(Mark::kBad).section(evil);
  const std::string html = page.render();
  EXPECT_THAT(html, Not(HasSubstr("<img src=x")));
  EXPECT_THAT(html, Not(HasSubstr("'&")));
  EXPECT_THAT(html, HasSubstr("<p>" + escaped + "</p>"));
  EXPECT_THAT(html, HasSubstr("<a href=\"" + escaped + "\">" + escaped + "</a>"));
  EXPECT_THAT(html, HasSubstr("<video controls preload=\"metadata\" src=\"" + escaped + "\">"));
}

TEST(Table, MarksRowsAndCellsAndExplainsTheColoursUsed) {
  Table t({"run", "RMSE [m]", "change"});
  t.numeric({1, 2});
  t.row({"a", "0.042", "+0.009"}, Mark::kBad, "row-a");
  t.row({"b", "0.040", Cell("0", "", Mark::kChanged)});
  t.row({Cell("c", "#run-c")});
  t.legend(Mark::kBad, "regressed");
  const std::string html = t.render();
  EXPECT_THAT(html, HasSubstr("<th class=\"num\">RMSE [m]</th>"));
  EXPECT_THAT(html, HasSubstr("<tr class=\"mark-bad\" id=\"row-a\"><td>a</td><td class=\"num\">0.042</td>"));
  EXPECT_THAT(html, HasSubstr("<td class=\"num mark-changed\">0</td>"));
  EXPECT_THAT(html, HasSubstr("<td><a href=\"#run-c\">c</a></td><td class=\"num\"></td>"));  // filled up
  EXPECT_THAT(html, HasSubstr("swatch mark-changed\"></span>changed"));
  EXPECT_THAT(html, HasSubstr("swatch mark-bad\"></span>regressed"));
  EXPECT_THAT(html, Not(HasSubstr("mark-good")));
  EXPECT_EQ(t.rows(), 3u);
  EXPECT_THROW(t.row({"1", "2", "3", "4"}), std::invalid_argument);
  EXPECT_THROW(t.numeric({3}), std::invalid_argument);
  EXPECT_THAT(Table({"x"}).row({"1"}).render(), Not(HasSubstr("legend")));
}

TEST(Section, InlinesPicturesThatDecodeBack) {
  cv::Mat bgr(20, 30, CV_8UC3, cv::Scalar(10, 200, 30));
  bgr(cv::Rect(5, 5, 4, 4)).setTo(cv::Scalar(255, 0, 0));
  Page page("p");
  page.section("pictures").image(bgr, "a <picture>").image(cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)), "");
  const std::string html = page.render();
  EXPECT_THAT(html, HasSubstr("alt=\"a &lt;picture&gt;\"><figcaption>a &lt;picture&gt;</figcaption></figure>"));
  const std::string png = inlined(html, "image/png");
  const cv::Mat back = cv::imdecode(std::vector<unsigned char>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, bgr, cv::NORM_INF), 0.0);
  const std::string gray = inlined(html, "image/png", 1);
  EXPECT_EQ(cv::imdecode(std::vector<unsigned char>(gray.begin(), gray.end()), cv::IMREAD_UNCHANGED).type(), CV_8UC1);
}

TEST(Section, TakesPngAndJpegBytesAndFilesAndRefusesTheRest) {
  std::vector<unsigned char> jpeg;
  cv::imencode(".jpg", cv::Mat(8, 8, CV_8UC3, cv::Scalar(1, 2, 3)), jpeg);
  Page page("p");
  Section& s = page.section("s");
  s.image_bytes(std::string(jpeg.begin(), jpeg.end()), "jpeg");
  EXPECT_THAT(page.render(), HasSubstr("src=\"data:image/jpeg;base64,/9j/"));
  EXPECT_THROW(s.image_bytes("GIF89a", "gif"), std::invalid_argument);
  EXPECT_THROW(s.image(cv::Mat(), "empty"), std::invalid_argument);
  EXPECT_THROW(s.image(cv::Mat(2, 2, CV_32FC1), "float"), std::invalid_argument);

  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "lavender_page_test";
  std::filesystem::create_directories(dir);
  cv::imwrite((dir / "a.png").string(), cv::Mat(3, 3, CV_8UC3, cv::Scalar(0, 0, 255)));
  s.image_file(dir / "a.png", "file");
  EXPECT_NE(inlined(page.render(), "image/png"), "");
  try {
    s.image_file(dir / "missing.png", "missing");
    ADD_FAILURE() << "a missing picture was taken";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("missing.png: no such file"));
  }
  std::filesystem::remove_all(dir);
}

TEST(Section, RendersTheResultsMarkdownTables) {
  const std::string md =
      "### smoke controller.mode=robust\n\n"
      "| Test number | Test type | RMSE [m] | Result |\n"
      "| --- | --- | ---: | --- |\n"
      "| test 1 | smoke | 0.052 | collision a \\| b |\n"
      "| overall | smoke | 0.052 ± 0.000 | 1/1 (100 %) |\n\n"
      "RMSE: lateral error <to the centerline>,\nover the row.\n\n"
      "#### test 1 (run_00_seed_1): 3/3 corridors\n\n"
      "| Corridor | Result |\n| ---: | --- |\n| 0 | success |\n";
  Page page("p");
  page.section("Table").markdown(md);
  const std::string html = page.render();
  EXPECT_THAT(html, HasSubstr("<h3>smoke controller.mode=robust</h3>"));
  EXPECT_THAT(html, HasSubstr("<h4>test 1 (run_00_seed_1): 3/3 corridors</h4>"));
  EXPECT_THAT(html, HasSubstr("<th>Test number</th><th>Test type</th><th class=\"num\">RMSE [m]</th><th>Result</th>"));
  EXPECT_THAT(html, HasSubstr("<td>test 1</td><td>smoke</td><td class=\"num\">0.052</td><td>collision a | b</td>"));
  EXPECT_THAT(html, HasSubstr("<td>overall</td><td>smoke</td><td class=\"num\">0.052 ± 0.000</td><td>1/1 (100 %)</td>"));
  EXPECT_THAT(html, HasSubstr("<p>RMSE: lateral error &lt;to the centerline&gt;, over the row.</p>"));
  EXPECT_THAT(html, HasSubstr("<th class=\"num\">Corridor</th><th>Result</th>"));
  EXPECT_THAT(html, Not(HasSubstr("---")));
}

TEST(Page, WritesItsFile) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "lavender_page_test_write" / "p.html";
  Page page("written");
  page.write(file);
  std::ifstream in(file);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, page.render());
  std::filesystem::remove_all(file.parent_path());
}

}  // namespace
}  // namespace lavender::html
