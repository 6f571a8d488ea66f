#pragma once
// Strict reading of YAML documents for scenario files.
//
// Every value is read through a YamlReader, which knows the dotted key path of the node, where it
// came from (file:line:column, or the `--set KEY=VALUE` that replaced it) and the allowed keys of
// each map. Anything unexpected — an unknown key, a duplicate key, a wrong type, a value out of its
// range, a non-finite number — throws InputError naming that place and the key.

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "duet/error.hpp"
#include "duet/types.hpp"

namespace duet::app {

// yaml-cpp 0.7 takes a quoted scalar left open at the end of the text as closed there (`name: "abc`
// and a newline reads as "abc "). The first quoted scalar (key or value) of `root` whose closing quote
// is not in `text`, the text it was parsed from: its mark and its dotted key path; nullopt when all
// are closed.
struct UnclosedQuote {
  YAML::Mark mark;
  std::string path;
};
std::optional<UnclosedQuote> find_unclosed_quote(const YAML::Node& root, const std::string& text);
// Throws InputError (bad YAML, at the quote's file:line:column and key) for such a scalar of `root`,
// parsed from `text`, the contents of `file`
void check_quotes_closed(const YAML::Node& root, const std::string& text, const std::string& file);

// Throws InputError at the first anchor (`&name`) or alias (`*name`) of `text`, the contents of
// `file`, naming its key: duet's YAML files have no use for them, and nested aliases expand
// exponentially (nine levels of nine make a 300-byte file of 387 million values when walked).
// It runs yaml-cpp's parser on the events alone, before any node graph is built or walked.
void refuse_anchors(const std::string& text, const std::string& file);

// "file:line:column" of a yaml-cpp mark (lines and columns counted from 1); "file" for a null mark
std::string at_mark(const std::string& file, const YAML::Mark& m);

class YamlReader {
 public:
  // Parses `path`; throws InputError (with file:line:column) on bad YAML or a missing file.
  static YamlReader from_file(const std::string& path);
  // For tests and overrides: the text is read as if it were the file `name`.
  static YamlReader from_string(const std::string& text, const std::string& name);

  // Applies `KEY=VALUE` overrides (VALUE read as YAML). A path component that is a number indexes a
  // sequence. Throws InputError naming the override when it is malformed.
  void apply_override(const std::string& assignment);
  // whether `--set` gave exactly this dotted key
  bool overridden(const std::string& key) const { return overridden_.count(key) > 0; }

  const YAML::Node& root() const { return root_; }
  const std::string& file() const { return file_; }

  // "file:line:column" of the node, or "--set KEY=VALUE" when the node (or a parent) was overridden.
  std::string where(const YAML::Node& node, const std::string& path) const;
  [[noreturn]] void fail(const YAML::Node& node, const std::string& path, const std::string& what) const;

  // A map node: checks that every key is in `allowed` and appears once.
  void check_map(const YAML::Node& node, const std::string& path, std::initializer_list<const char*> allowed) const;
  void check_map(const YAML::Node& node, const std::string& path, const std::vector<std::string>& allowed) const;

  // Typed reads of child `key` of map `parent` at `path`. The optional versions return nullopt when
  // the key is absent; the others use `fallback`.
  std::optional<double> number(const YAML::Node& parent, const std::string& path, const char* key, double min,
                               double max) const;
  double number(const YAML::Node& parent, const std::string& path, const char* key, double fallback, double min,
                double max) const;
  int integer(const YAML::Node& parent, const std::string& path, const char* key, int fallback, int min,
              int max) const;
  bool boolean(const YAML::Node& parent, const std::string& path, const char* key, bool fallback) const;
  std::string string(const YAML::Node& parent, const std::string& path, const char* key,
                     const std::string& fallback) const;
  // Scalar `node`'s text, refused if it holds a control character (U+0000-U+001F, U+007F): the
  // emitter writes one as it is, and a lone carriage return reads back as a line break, so the
  // resolved scenario would not read back to itself. `string` reads through it.
  const std::string& text(const YAML::Node& node, const std::string& path) const;
  std::string choice(const YAML::Node& parent, const std::string& path, const char* key, const std::string& fallback,
                     std::initializer_list<const char*> choices) const;
  // A scalar (broadcast to every element) or a list of exactly N numbers, each in [min, max].
  template <int N>
  std::optional<Eigen::Matrix<double, N, 1>> vector(const YAML::Node& parent, const std::string& path,
                                                    const char* key, double min, double max) const;
  template <int N>
  Eigen::Matrix<double, N, 1> vector(const YAML::Node& parent, const std::string& path, const char* key,
                                     const Eigen::Matrix<double, N, 1>& fallback, double min, double max) const {
    return vector<N>(parent, path, key, min, max).value_or(fallback);
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  double to_number(const YAML::Node& node, const std::string& path, double min, double max) const;
  std::string file_;
  YAML::Node root_;
  std::map<std::string, std::string> overridden_;  // dotted path -> the --set text
};

}  // namespace duet::app
