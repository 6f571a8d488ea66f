#include "yaml_reader.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include <yaml-cpp/eventhandler.h>

#include "paths.hpp"

namespace duet::app {
namespace {

std::string describe_range(double min, double max) {
  std::ostringstream s;
  s.precision(10);
  if (std::isinf(min) && std::isinf(max)) return "a finite number";
  if (std::isinf(max)) s << "a number >= " << min;
  else if (std::isinf(min)) s << "a number <= " << max;
  else s << "a number in [" << min << ", " << max << "]";
  return s.str();
}

std::vector<std::string> split_path(const std::string& key) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = key.find('.', start);
    parts.push_back(key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return parts;
}

// a path component that indexes a list of `size` elements: digits only, below size
bool is_index(const std::string& s, std::size_t size) {
  if (s.empty() || s.size() > 9 || s.find_first_not_of("0123456789") != std::string::npos) return false;
  return std::stoul(s) < size;
}

// The offset of the quote that closes the one at text[open] (in "…" a backslash escapes the next
// character, in '…' a doubled quote is one quote), npos when the text ends first
std::size_t closing_quote(const std::string& text, std::size_t open) {
  const char q = text[open];
  for (std::size_t i = open + 1; i < text.size(); ++i) {
    if (q == '"' && text[i] == '\\') {
      ++i;
    } else if (text[i] == q) {
      if (q == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;
      } else {
        return i;
      }
    }
  }
  return std::string::npos;
}

// The yaml-cpp events of a document, with the key path of each: stops the parse at the first anchor
// or alias (Stop). A collection used as a map key is labelled "?".
class AnchorFinder final : public YAML::EventHandler {
 public:
  struct Stop {
    YAML::Mark mark;
    std::string path;
    std::string name;  // "&a" or "*a"
  };

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override { placed(); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { throw Stop{m, path(), "*"}; }
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t, const std::string& value) override {
    if (at_key()) {
      frames_.back().key = value;
      frames_.back().key_next = false;
    } else {
      placed();
    }
  }
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    open(true);
  }
  void OnMapEnd() override { close(); }
  void OnAnchor(const YAML::Mark& m, const std::string& name) override { throw Stop{m, path(), "&" + name}; }

  // the dotted key path of the node being read (list elements by index)
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      if (f.map && f.key_next) break;
      p += (p.empty() ? "" : ".") + (f.map ? f.key : std::to_string(f.index));
    }
    return p;
  }

 private:
  struct Frame {
    bool map = false;
    bool as_key = false;   // this collection is a key of the map around it
    bool key_next = true;  // (a map) the next node is a key
    std::string key;       // (a map) the key of the value being read
    std::size_t index = 0; // (a list) the index of the element being read
  };
  bool at_key() const { return !frames_.empty() && frames_.back().map && frames_.back().key_next; }
  // a value is complete in the innermost collection: a map expects a key next, a list its next element
  void placed() {
    if (frames_.empty()) return;
    Frame& f = frames_.back();
    if (f.map) f.key_next = true;
    else ++f.index;
  }
  void open(bool map) {
    Frame f;
    f.map = map;
    if (at_key()) {
      frames_.back().key = "?";
      frames_.back().key_next = false;
      f.as_key = true;
    }
    frames_.push_back(f);
  }
  void close() {
    const bool as_key = frames_.back().as_key;
    frames_.pop_back();
    if (!as_key) placed();
  }
  std::vector<Frame> frames_;
};

// the name of the anchor or alias whose & or * is at text[at]: up to a blank or a flow indicator
std::string anchor_name_at(const std::string& text, std::size_t at) {
  std::size_t end = at + 1;
  while (end < text.size() && std::string(" \t\r\n,[]{}").find(text[end]) == std::string::npos) ++end;
  return text.substr(at, end - at);
}

}  // namespace

void refuse_anchors(const std::string& text, const std::string& file) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  AnchorFinder finder;
  const auto refuse = [&](const YAML::Mark& m, const std::string& path, const std::string& name) {
    const std::string kind = name[0] == '&' ? "anchor" : "alias";
    throw InputError(at_mark(file, m), path,
                     "YAML " + kind + " '" + name + "': anchors and aliases are not accepted (write each value out)");
  };
  // yaml-cpp's marks are byte offsets after a UTF-8 byte-order mark
  const std::size_t bom = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  try {
    parser.HandleNextDocument(finder);
  } catch (const AnchorFinder::Stop& stop) {
    std::string name = stop.name;
    const std::size_t at = bom + static_cast<std::size_t>(std::max(stop.mark.pos, 0));
    if (name == "*" && at < text.size() && text[at] == '*') name = anchor_name_at(text, at);
    refuse(stop.mark, stop.path, name);
  } catch (const YAML::ParserException& e) {
    // an alias of no anchor is one too; any other bad YAML is reported by YAML::Load, which follows
    const std::size_t at = bom + static_cast<std::size_t>(std::max(e.mark.pos, 0));
    if (e.msg == YAML::ErrorMsg::UNKNOWN_ANCHOR)
      refuse(e.mark, finder.path(), at < text.size() && text[at] == '*' ? anchor_name_at(text, at) : "*");
  }
}

std::optional<UnclosedQuote> find_unclosed_quote(const YAML::Node& root, const std::string& text) {
  // yaml-cpp's marks are byte offsets after a UTF-8 byte-order mark
  const std::size_t bom = text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0;
  std::optional<UnclosedQuote> found;
  const auto scalar = [&](const YAML::Node& n, const std::string& path) {
    const YAML::Mark m = n.Mark();
    if (m.is_null() || m.pos < 0) return;
    const std::size_t at = bom + static_cast<std::size_t>(m.pos);
    // (a block scalar's mark is at its | or >: not a quote)
    if (at >= text.size() || (text[at] != '"' && text[at] != '\'')) return;
    if (closing_quote(text, at) == std::string::npos) found = UnclosedQuote{m, path};
  };
  const auto walk = [&](const auto& self, const YAML::Node& n, const std::string& path) -> void {
    if (found) return;
    if (n.IsScalar()) {
      scalar(n, path);
    } else if (n.IsMap()) {
      for (const auto& kv : n) {
        const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : "?";
        const std::string child = path.empty() ? key : path + "." + key;
        scalar(kv.first, child);
        self(self, kv.second, child);
      }
    } else if (n.IsSequence()) {
      std::size_t i = 0;
      for (const auto& x : n) self(self, x, path + (path.empty() ? "" : ".") + std::to_string(i++));
    }
  };
  walk(walk, root, "");
  return found;
}

void check_quotes_closed(const YAML::Node& root, const std::string& text, const std::string& file) {
  if (const auto open = find_unclosed_quote(root, text))
    throw InputError(at_mark(file, open->mark), open->path,
                     "bad YAML: the quote opened here is not closed before the end of the file");
}

std::string at_mark(const std::string& file, const YAML::Mark& m) {
  if (m.is_null()) return file;
  return file + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

YamlReader YamlReader::from_file(const std::string& path) {
  if (!std::filesystem::exists(path)) throw InputError(path, "", "no such file");
  if (std::filesystem::is_directory(path)) throw InputError(path, "", "is a folder, not a scenario file");
  return from_string(read_text(path), path);
}

YamlReader YamlReader::from_string(const std::string& text, const std::string& name) {
  YamlReader r;
  r.file_ = name;
  refuse_anchors(text, name);
  try {
    r.root_ = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(at_mark(name, e.mark), "", "bad YAML: " + e.msg);
  }
  check_quotes_closed(r.root_, text, name);
  if (!r.root_.IsDefined() || r.root_.IsNull())
    throw InputError(name, "", "the file is empty (a scenario file is a YAML map of keys)");
  if (!r.root_.IsMap()) {
    const YAML::Mark m = r.root_.Mark();
    const std::string at = at_mark(name, m);
    throw InputError(at, "", std::string("a scenario file must be a YAML map of keys, this one is a ") +
                                 (r.root_.IsSequence() ? "list" : "single value"));
  }
  return r;
}

void YamlReader::apply_override(const std::string& assignment) {
  const std::string where = "--set " + assignment;
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) throw InputError(where, "", "expected KEY=VALUE");
  const std::string key = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  YAML::Node value;
  try {
    refuse_anchors(text, where);
  } catch (const InputError& e) {
    throw InputError(where, key, "VALUE holds a YAML anchor or alias: they are not accepted (write each value out)");
  }
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(where, key, "VALUE is not valid YAML: " + e.msg);
  }
  if (find_unclosed_quote(value, text)) throw InputError(where, key, "VALUE opens a quote that it does not close");
  if (text.empty() || value.IsNull()) throw InputError(where, key, "missing VALUE");
  const std::vector<std::string> parts = split_path(key);
  for (const std::string& p : parts)
    if (p.empty()) throw InputError(where, key, "empty component in the key");
  // walk down, creating maps where keys are absent (an unknown key is then reported by the schema)
  std::vector<YAML::Node> chain{root_};
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    YAML::Node next;
    if (cur.IsSequence()) {
      if (!is_index(parts[i], cur.size()))
        throw InputError(where, key, "'" + parts[i] + "' is not an index of the list at this place");
      next = cur[std::stoul(parts[i])];
    } else {
      if (!cur.IsMap() && !cur.IsNull())
        throw InputError(where, key, "'" + parts[i - 1] + "' holds a value, not a map of keys");  // i > 0: the root is a map
      if (!cur[parts[i]]) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (parent.IsSequence()) {
    if (!is_index(last, parent.size()))
      throw InputError(where, key, "'" + last + "' is not an index of the list at this place");
    parent[std::stoul(last)] = value;
  } else {
    if (!parent.IsMap() && !parent.IsNull())
      throw InputError(where, key, "'" + key.substr(0, key.rfind('.')) + "' holds a value, not a map of keys");
    parent[last] = value;
  }
  overridden_[key] = where;
}

std::string YamlReader::where(const YAML::Node& node, const std::string& path) const {
  // the deepest overridden prefix of `path` wins
  for (std::string p = path.substr(0, path.find('['));;) {
    if (auto it = overridden_.find(p); it != overridden_.end()) return it->second;
    const std::size_t dot = p.rfind('.');
    if (dot == std::string::npos) break;
    p.resize(dot);
  }
  return at_mark(file_, node.IsDefined() ? node.Mark() : YAML::Mark::null_mark());
}

void YamlReader::fail(const YAML::Node& node, const std::string& path, const std::string& what) const {
  throw InputError(where(node, path), path, what);
}

void YamlReader::check_map(const YAML::Node& node, const std::string& path,
                           std::initializer_list<const char*> allowed) const {
  check_map(node, path, std::vector<std::string>(allowed.begin(), allowed.end()));
}

void YamlReader::check_map(const YAML::Node& node, const std::string& path,
                           const std::vector<std::string>& allowed) const {
  if (!node.IsMap()) fail(node, path, "expected a map of keys");
  std::set<std::string> seen;
  for (const auto& kv : node) {
    if (!kv.first.IsScalar()) fail(kv.first, path, "a key must be a plain name, not a list or a map");
    const std::string k = kv.first.Scalar();
    const std::string full = join(path, k);
    if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) {
      std::string list;
      for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError(where(kv.first, full), full, "unknown key (expected one of: " + list + ")");
    }
    if (!seen.insert(k).second) throw InputError(where(kv.first, full), full, "duplicate key");
  }
}

double YamlReader::to_number(const YAML::Node& node, const std::string& path, double min, double max) const {
  if (!node.IsScalar()) fail(node, path, "expected " + describe_range(min, max));
  const std::string& s = node.Scalar();
  double x = 0.0;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), x);
  if (s.empty() || ec != std::errc() || ptr != s.data() + s.size())
    fail(node, path, "'" + s + "' is not a number (expected " + describe_range(min, max) + ")");
  if (!std::isfinite(x)) fail(node, path, "'" + s + "' is not finite (expected " + describe_range(min, max) + ")");
  if (x < min || x > max) fail(node, path, "value " + s + " is out of range (expected " + describe_range(min, max) + ")");
  return x;
}

std::optional<double> YamlReader::number(const YAML::Node& parent, const std::string& path, const char* key,
                                         double min, double max) const {
  const YAML::Node n = parent[key];
  if (!n) return std::nullopt;
  return to_number(n, join(path, key), min, max);
}

double YamlReader::number(const YAML::Node& parent, const std::string& path, const char* key, double fallback,
                          double min, double max) const {
  return number(parent, path, key, min, max).value_or(fallback);
}

int YamlReader::integer(const YAML::Node& parent, const std::string& path, const char* key, int fallback, int min,
                        int max) const {
  const YAML::Node n = parent[key];
  if (!n) return fallback;
  const std::string full = join(path, key);
  const double x = to_number(n, full, min, max);
  if (x != std::floor(x)) fail(n, full, "expected an integer in [" + std::to_string(min) + ", " + std::to_string(max) + "]");
  return static_cast<int>(x);
}

bool YamlReader::boolean(const YAML::Node& parent, const std::string& path, const char* key, bool fallback) const {
  const YAML::Node n = parent[key];
  if (!n) return fallback;
  const std::string full = join(path, key);
  if (n.IsScalar()) {
    const std::string& s = n.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
  }
  fail(n, full, "expected true or false");
}

std::string YamlReader::string(const YAML::Node& parent, const std::string& path, const char* key,
                               const std::string& fallback) const {
  const YAML::Node n = parent[key];
  if (!n) return fallback;
  if (!n.IsScalar()) fail(n, join(path, key), "expected a string");
  return text(n, join(path, key));
}

const std::string& YamlReader::text(const YAML::Node& node, const std::string& path) const {
  for (const char c : node.Scalar()) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) {
      char code[8];
      std::snprintf(code, sizeof code, "%04X", u);
      fail(node, path, std::string("a string cannot hold a control character (U+") + code + ")");
    }
  }
  return node.Scalar();
}

std::string YamlReader::choice(const YAML::Node& parent, const std::string& path, const char* key,
                               const std::string& fallback, std::initializer_list<const char*> choices) const {
  const std::string s = string(parent, path, key, fallback);
  for (const char* c : choices)
    if (s == c) return s;
  std::string list;
  for (const char* c : choices) list += (list.empty() ? "" : " | ") + std::string(c);
  fail(parent[key], join(path, key), "'" + s + "' is not one of: " + list);
}

template <int N>
std::optional<Eigen::Matrix<double, N, 1>> YamlReader::vector(const YAML::Node& parent, const std::string& path,
                                                              const char* key, double min, double max) const {
  const YAML::Node n = parent[key];
  if (!n) return std::nullopt;
  const std::string full = join(path, key);
  Eigen::Matrix<double, N, 1> v;
  if (n.IsScalar()) {
    v.setConstant(to_number(n, full, min, max));
    return v;
  }
  if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N))
    fail(n, full, "expected a number or a list of " + std::to_string(N) + " numbers");
  for (int i = 0; i < N; ++i) v[i] = to_number(n[i], full + "[" + std::to_string(i) + "]", min, max);
  return v;
}

template std::optional<Eigen::Matrix<double, 3, 1>> YamlReader::vector<3>(const YAML::Node&, const std::string&,
                                                                          const char*, double, double) const;
template std::optional<Eigen::Matrix<double, 6, 1>> YamlReader::vector<6>(const YAML::Node&, const std::string&,
                                                                          const char*, double, double) const;
template std::optional<Eigen::Matrix<double, 8, 1>> YamlReader::vector<8>(const YAML::Node&, const std::string&,
                                                                          const char*, double, double) const;

}  // namespace duet::app
