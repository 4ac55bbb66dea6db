// Escaping, base64 (RFC 4648's test vectors) and links to files.
#include <gtest/gtest.h>

#include "lavender/html/text.h"

namespace lavender::html {
namespace {

const std::string kReplacement = "\xEF\xBF\xBD";  // U+FFFD

TEST(Escape, TurnsMarkupIntoEntities) {
  EXPECT_EQ(escape("<script>alert('x') & \"y\"</script>"),
            "&lt;script&gt;alert(&#39;x&#39;) &amp; &quot;y&quot;&lt;/script&gt;");
  EXPECT_EQ(escape("&amp;"), "&amp;amp;");  // text is text: an entity in it is shown as written
  EXPECT_EQ(escape(""), "");
}

TEST(Escape, KeepsUtf8AndWhitespace) {
  const std::string text = "0.052 ± 0.004 – Über €, 𝄞\ttab\nline\r";
  EXPECT_EQ(escape(text), text);
}

TEST(Escape, ReplacesControlCharactersAndBytesThatAreNotUtf8) {
  EXPECT_EQ(escape(std::string("a\0b", 3)), "a" + kReplacement + "b");
  EXPECT_EQ(escape("\x01\x1b[31m\x7f"), kReplacement + kReplacement + "[31m" + kReplacement);
  EXPECT_EQ(escape("\xC2\x85"), kReplacement);           // C1 control (NEL)
  EXPECT_EQ(escape("a\xFF" "b"), "a" + kReplacement + "b");  // never a UTF-8 byte
  EXPECT_EQ(escape("\xC3"), kReplacement);               // a sequence cut short
  EXPECT_EQ(escape("\xC0\xAF"), kReplacement + kReplacement);                 // overlong '/'
  EXPECT_EQ(escape("\xED\xA0\x80"), kReplacement + kReplacement + kReplacement);  // a surrogate
  EXPECT_EQ(escape("\xF4\x90\x80\x80"), kReplacement + kReplacement + kReplacement + kReplacement);  // > U+10FFFF
  EXPECT_EQ(escape("\xE2\x82<"), kReplacement + kReplacement + "&lt;");  // a cut sequence hides no markup
}

// RFC 4648, section 10.
TEST(Base64, EncodesTheRfc4648TestVectors) {
  EXPECT_EQ(base64(""), "");
  EXPECT_EQ(base64("f"), "Zg==");
  EXPECT_EQ(base64("fo"), "Zm8=");
  EXPECT_EQ(base64("foo"), "Zm9v");
  EXPECT_EQ(base64("foob"), "Zm9vYg==");
  EXPECT_EQ(base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(base64("foobar"), "Zm9vYmFy");
}

TEST(Base64, EncodesEveryByteValue) {
  // The alphabet's last two characters and bytes above 0x7f (signed chars).
  EXPECT_EQ(base64(std::string("\x00\xff\xfe", 3)), "AP/+");
  EXPECT_EQ(base64("\xfb\xff"), "+/8=");
  EXPECT_EQ(base64("\x89PNG\r\n\x1a\n"), "iVBORw0KGgo=");
  std::string all;
  for (int b = 0; b < 256; ++b) all += static_cast<char>(b);
  const std::string encoded = base64(all);
  EXPECT_EQ(encoded.size(), 344u);  // 4 * ceil(256 / 3)
  EXPECT_EQ(encoded.substr(0, 8), "AAECAwQF");
  EXPECT_EQ(encoded.substr(encoded.size() - 8), "/P3+/w==");
}

TEST(DataUri, NamesTheTypeAndEncodesTheBytes) {
  EXPECT_EQ(data_uri("image/png", "foo"), "data:image/png;base64,Zm9v");
}

TEST(PathUrl, PercentEncodesEachPartOfARelativePath) {
  EXPECT_EQ(path_url("run_00_seed_1/run.mp4"), "run_00_seed_1/run.mp4");
  EXPECT_EQ(path_url("run 1/a#b?c.png"), "run%201/a%23b%3Fc.png");
  EXPECT_EQ(path_url("javascript:alert(1)"), "javascript%3Aalert%281%29");  // stays a relative path
  EXPECT_EQ(path_url("\"><img>"), "%22%3E%3Cimg%3E");
  EXPECT_EQ(path_url("ü"), "%C3%BC");
}

}  // namespace
}  // namespace lavender::html
