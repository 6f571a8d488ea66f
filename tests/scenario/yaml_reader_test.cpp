// The strict YAML reader (app/schema/yaml_reader.hpp): a quoted scalar left open at the end of the text,
// which yaml-cpp 0.7 reads as closed there, is found and refused with its place and key; anchors and
// aliases are refused at their place, before anything walks the nodes they would multiply.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include "duet/error.hpp"
#include "robot_setup.hpp"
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

InputError refusal(const std::string& text) {
  try {
    YamlReader::from_string(text, "s.yaml");
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "accepted: " << text;
  return InputError("", "", "");
}

TEST(YamlAnchors, AnAnchorIsRefusedAtItsPlaceWithItsKey) {
  const InputError e = refusal("name: x\nik:\n  gains: &g {K: 400}\n");
  EXPECT_EQ(e.where(), "s.yaml:3:10");
  EXPECT_EQ(e.key(), "ik.gains");
  EXPECT_NE(std::string(e.what()).find("YAML anchor '&g': anchors and aliases are not accepted"), std::string::npos);
  const InputError in_list = refusal("phases:\n  - {name: a}\n  - &p {name: b}\n");
  EXPECT_EQ(in_list.where(), "s.yaml:3:5");
  EXPECT_EQ(in_list.key(), "phases.1");
}

TEST(YamlAnchors, AnAliasIsRefusedAtItsPlaceWithItsKey) {
  // an alias always follows its anchor (refused first); alone it names no anchor
  const InputError e = refusal("name: x\nik:\n  mode: constrained\n  gains: {K: *k}\n");
  EXPECT_EQ(e.where(), "s.yaml:4:14");
  EXPECT_EQ(e.key(), "ik.gains.K");
  EXPECT_NE(std::string(e.what()).find("YAML alias '*k'"), std::string::npos);
}

TEST(YamlAnchors, NestedAliasesAreRefusedBeforeTheyExpand) {
  // nine levels of nine aliases: 387 million values to whatever walks the node graph
  std::string text = "a: &a [1, 2, 3, 4, 5, 6, 7, 8, 9]\n";
  for (char c = 'b'; c <= 'i'; ++c) {
    text += std::string(1, c) + ": &" + c + " [";
    for (int i = 0; i < 9; ++i) text += std::string(i ? ", " : "") + "*" + static_cast<char>(c - 1);
    text += "]\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  const InputError e = refusal(text);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(e.where(), "s.yaml:1:4");
  EXPECT_EQ(e.key(), "a");
  EXPECT_LT(seconds, 0.1);
}

TEST(YamlAnchors, AmpersandsAndStarsInValuesAreNotAnchors) {
  EXPECT_NO_THROW(YamlReader::from_string("description: 'a & b, *c'\nname: \"*x &y\"\nexpect: [a * 2 == 1]\n", "s.yaml"));
}

TEST(YamlAnchors, AnOverrideWithAnAnchorOrAliasIsRefused) {
  YamlReader r = YamlReader::from_string("name: x\n", "s.yaml");
  for (const char* set : {"ik.gains.K=&k [1, 2, 3, 4, 5, 6]", "ik.gains.K=*k", "phases=[&p {name: a}, *p]"}) {
    try {
      r.apply_override(set);
      ADD_FAILURE() << "accepted: " << set;
    } catch (const InputError& e) {
      EXPECT_EQ(e.where(), std::string("--set ") + set);
      EXPECT_NE(std::string(e.what()).find("VALUE holds a YAML anchor or alias"), std::string::npos) << e.what();
    }
  }
}

TEST(YamlAnchors, AHomePoseWithAnAliasIsRefused) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() / "duet_home_alias.yaml";
  std::ofstream(file) << "torso_yaw: &z 0\ntorso_pitch: *z\n";
  try {
    read_home_pose(file.string());
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where(), file.string() + ":1:12");
    EXPECT_EQ(e.key(), "torso_yaw");
  }
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace duet::app
