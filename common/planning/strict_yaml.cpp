#include "planning/strict_yaml.hpp"

#include <sys/stat.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "planning/config.hpp"

namespace delta::planning {
namespace {

// Walks a document: explicit tags ("!!str 5", "!foo") and aliases are refused, naming the key path.
void check_node(const YAML::Node& n, const std::string& path, const std::string& name) {
  const std::string where = path.empty() ? "config" : path;
  const std::string& tag = n.Tag();
  if (!(tag.empty() || tag == "?" || tag == "!"))
    throw ConfigError(where, "the tag '" + tag + "' in " + name, "plain YAML without tags");
  if (n.IsMap()) {
    for (const auto& kv : n) {
      if (!kv.first.IsScalar())
        throw ConfigError(where, "a non-text key in " + name, "keys that are plain words");
      check_node(kv.first, path, name);
      check_node(kv.second, path.empty() ? kv.first.Scalar() : path + "." + kv.first.Scalar(),
                 name);
    }
  } else if (n.IsSequence()) {
    for (std::size_t i = 0; i < n.size(); ++i)
      check_node(n[i], path + "[" + std::to_string(i) + "]", name);
  }
}

// Refuses, before yaml-cpp sees them, the inputs yaml-cpp 0.7 never returns from (tests/fuzz).
void refuse_unparsable(const std::string& text, const std::string& name) {
  // yaml-cpp 0.7 never returns from a document with a ',' outside a flow collection where a
  // node starts: at the start of a line (",", "- a\n,b"), after an indicator ("--- ,") or right
  // after a quoted scalar ("\"\",\"\"") or a flow collection ("[m], x"), found by tests/fuzz. Such
  // a ',' is refused before yaml-cpp sees it; a ',' inside a plain scalar ("a, b"), a quoted one or
  // a comment is left alone. The same for a tag that holds a ','.
  int no = 1;
  long depth = 0;
  char quote = 0;       // the open quoted scalar's quote, or 0
  char prev = 0;        // previous non-blank character on the line outside quotes (0: none)
  bool closed = false;  // prev closed a quoted scalar
  std::size_t line_at = 0;
  // Refuses the input, naming the current line (number and text) and what is allowed.
  const auto refuse = [&](const std::string& allowed) {
    const auto eol = text.find('\n', line_at);
    throw ConfigError("file",
                      name + " line " + std::to_string(no) + " ('" +
                          text.substr(line_at, eol == std::string::npos ? eol : eol - line_at) +
                          "')",
                      allowed);
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      if (quote) {
        // yaml-cpp 0.7 and this scan disagree on where a quoted scalar that runs on to the next
        // line ends (a " #" in it; tests/fuzz), and none of our formats needs one: refused.
        refuse("quoted text that ends on its own line");
      }
      ++no;
      line_at = i + 1;
      prev = 0;
      closed = false;
      continue;
    }
    if (quote == '"') {
      if (c == '\\')
        ++i;
      else if (c == '"')
        quote = 0, prev = c, closed = true;
      continue;
    }
    if (quote == '\'') {
      if (c == '\'' && i + 1 < text.size() && text[i + 1] == '\'')
        ++i;
      else if (c == '\'')
        quote = 0, prev = c, closed = true;
      continue;
    }
    if (c == ' ' || c == '\t' || c == '\r') continue;
    if (c == '#' && (i == line_at || text[i - 1] == ' ' || text[i - 1] == '\t')) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == ',' && depth <= 0 &&
        (prev == 0 || closed || std::string("-:?|>]}").find(prev) != std::string::npos)) {
      refuse("YAML without a ',' that starts a node outside [ ] or { }");
    }
    // Where a node starts: the line's first character, after an indicator, or after a quoted
    // scalar closed.
    const bool node_start =
        prev == 0 || closed || std::string("-:?,[{").find(prev) != std::string::npos;
    if (c == '!' && node_start) {
      // A tag never returns from yaml-cpp 0.7 as the document's root when a ',' follows in or
      // after its token ("!a,b", " !a ,w"; tests/fuzz). None of our formats has a tag: one that
      // is not a mapping value ("key: !tag v", refused below naming the key), or that holds a
      // ',', is refused here.
      std::size_t end = i;
      while (end < text.size() && std::string(" \t\r\n").find(text[end]) == std::string::npos)
        ++end;
      if (prev != ':' || text.find(',', i) < end) {
        refuse("plain YAML without tags ('!')");
      }
    }
    if ((c == '"' || c == '\'') &&
        (prev == 0 || closed || std::string(":-?,[{").find(prev) != std::string::npos)) {
      quote = c;
      continue;
    }
    // '[' and '{' open a flow collection only where a node starts ("ke{y: 1" is a plain
    // scalar, and a ',' at the start of the next line is still outside any flow collection).
    if ((c == '[' || c == '{') && node_start && ++depth > 16)  // yaml-cpp backtracks per level
      throw ConfigError("file", name + " line " + std::to_string(no),
                        "YAML nested at most 16 [ ] or { } deep");
    if ((c == ']' || c == '}') && depth > 0) --depth;
    prev = c;
    closed = false;
  }
}

}  // namespace

bool is_quoted_scalar(const YAML::Node& n) {
  return n.IsScalar() && n.Tag() == "!";
}

YAML::Node parse_strict_yaml(const std::string& text, const std::string& name) {
  if (text.find('*') != std::string::npos || text.find('&') != std::string::npos) {
    // Aliases can multiply a small file into a huge document: refused outright (a '*' or '&'
    // inside a comment or a quoted string is refused too; none of our formats needs one).
    std::istringstream is(text);
    std::string line;
    int no = 0;
    while (std::getline(is, line)) {
      ++no;
      const auto hash = line.find('#');
      const std::string code = line.substr(0, hash);
      if (code.find('*') != std::string::npos || code.find('&') != std::string::npos)
        throw ConfigError("file", name + " line " + std::to_string(no) + " ('" + code + "')",
                          "YAML without anchors or aliases ('&', '*')");
    }
  }
  refuse_unparsable(text, name);
  std::vector<YAML::Node> docs;
  try {
    docs = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError("file", name + " (" + e.what() + ")", "valid YAML");
  }
  if (docs.size() != 1)
    throw ConfigError("file", name + " (" + std::to_string(docs.size()) + " YAML documents)",
                      "exactly one YAML document (nothing after a second '---')");
  check_node(docs.front(), "", name);
  return docs.front();
}

YAML::Node load_strict_yaml(const std::string& path) {
  const std::string name = "'" + path + "'";
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw ConfigError("file", name, "a readable YAML file");
  if (!S_ISREG(st.st_mode))
    throw ConfigError("file",
                      name + (S_ISDIR(st.st_mode) ? " (a folder)" : " (not a regular file)"),
                      "a readable YAML file");
  constexpr off_t kMaxBytes = 1 << 20;
  if (st.st_size > kMaxBytes)
    throw ConfigError("file", name + " (" + std::to_string(st.st_size) + " bytes)",
                      "a YAML file of at most 1 MiB");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("file", name, "a readable YAML file");
  std::ostringstream os;
  os << in.rdbuf();
  if (in.bad()) throw ConfigError("file", name, "a readable YAML file");
  return parse_strict_yaml(os.str(), name);
}

}  // namespace delta::planning
