// The strict YAML reader (app/yaml_reader.hpp): a quoted scalar left open at the end of the text,
// which yaml-cpp 0.7 reads as closed there, is found and refused with its place and key.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <string>

#include "duet/error.hpp"
#include "yaml_reader.hpp"

namespace duet::app {
namespace {

std::optional<UnclosedQuote> unclosed(const std::string& text) { return find_unclosed_quote(YAML::Load(text), text); }

TEST(YamlQuotes, YamlCppTakesAQuoteLeftOpenAtTheEndAsClosed) {
  // the gap this check closes: no exception, and the rest of the file is the value
  EXPECT_EQ(YAML::Load("name: \"abc\n")["name"].Scalar(), "abc ");
  EXPECT_EQ(YAML::Load("a: 1\nb: 'x\n  c: 2\n")["b"].Scalar(), "x c: 2 ");
}

TEST(YamlQuotes, ClosedQuotesPassWhateverTheyHold) {
  EXPECT_FALSE(unclosed("a: \"x\"\nb: 'y'\n"));
  EXPECT_FALSE(unclosed("a: \"say \\\"hi\\\"\"\n"));      // escaped double quotes
  EXPECT_FALSE(unclosed("a: 'it''s'\n"));                  // a doubled single quote
  EXPECT_FALSE(unclosed("a: \"two\n  lines\"\n"));         // a quoted scalar over two lines
  EXPECT_FALSE(unclosed("a: |\n  \"not a quote\n"));       // a block scalar holding a quote
  EXPECT_FALSE(unclosed("a: 1  # a \"comment\n"));         // a quote in a comment
  EXPECT_FALSE(unclosed("a: don't\n"));                    // a plain scalar holding a quote
  EXPECT_FALSE(unclosed("\"k\": ['q', \"r\"]\n"));         // a quoted key, quotes in a flow list
  EXPECT_FALSE(unclosed("a: \xc2\xb0\nb: \"x\"\n"));      // multi-byte UTF-8 before the quote
  EXPECT_FALSE(unclosed("\xef\xbb\xbf" "a: 1\r\nb: \"x\"\r\n"));  // byte-order mark, CRLF
}

TEST(YamlQuotes, AnOpenQuoteIsFoundWithItsPlaceAndKey) {
  const auto d = unclosed("name: x\nik:\n  mode: \"task\n");
  ASSERT_TRUE(d);
  EXPECT_EQ(d->path, "ik.mode");
  EXPECT_EQ(d->mark.line, 2);
  EXPECT_EQ(d->mark.column, 8);
  const auto s = unclosed("a: 1\nb: 'x\n  c: 2\n");
  ASSERT_TRUE(s);
  EXPECT_EQ(s->path, "b");
  const auto l = unclosed("\xef\xbb\xbf" "list:\r\n  - 1\r\n  - \"two\r\n");
  ASSERT_TRUE(l);
  EXPECT_EQ(l->path, "list.1");
  EXPECT_EQ(l->mark.line, 2);
}

TEST(YamlQuotes, TheReaderRefusesAnOpenQuoteInAFileAndInAnOverride) {
  try {
    YamlReader::from_string("name: \"abc\n", "s.yaml");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), "s.yaml:1:7");
    EXPECT_EQ(e.key(), "name");
  }
  YamlReader r = YamlReader::from_string("name: x\n", "s.yaml");
  EXPECT_THROW(r.apply_override("ik.mode=\"task\n"), InputError);
  r.apply_override("ik.mode=\"task\"");
  EXPECT_EQ(r.root()["ik"]["mode"].Scalar(), "task");
}

}  // namespace
}  // namespace duet::app
