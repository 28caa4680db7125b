// Numbers of a task text by key path: found through yaml-cpp's node marks, replaced in the
// text itself so that comments and layout survive (yaml-cpp's emitter would drop them).

#include <quatasc/study/task_values.hpp>

#include "study/text.hpp"
#include "yaml/yaml_values.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <stdexcept>

namespace quatasc::study {
namespace {

std::vector<std::string> split_path(const std::string& key_path) {
  std::vector<std::string> segments = text::split(key_path, '.');
  // split() ends the last segment at a final '.': "a." has an empty segment all the same.
  if (key_path.empty() || key_path.back() == '.') segments.emplace_back();
  for (const std::string& s : segments)
    if (s.empty()) throw std::invalid_argument("key path '" + key_path + "': an empty segment");
  return segments;
}

bool whole_number(const std::string& s, std::size_t& index) {
  if (s.empty() || !std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; })) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), index);
  return ec == std::errc() && ptr == s.data() + s.size();
}

// The element of `sequence` that `segment` selects (by name, else by index); throws naming
// what the sequence holds.
YAML::Node select_element(const YAML::Node& sequence, const std::string& segment, const std::string& where) {
  std::vector<std::string> names;
  for (const YAML::Node& element : sequence) {
    const YAML::Node name = element.IsMap() ? element["name"] : YAML::Node();
    if (name && name.IsScalar()) {
      if (name.Scalar() == segment) return element;
      names.push_back(name.Scalar());
    }
  }
  std::size_t index = 0;
  if (whole_number(segment, index)) {
    if (index < sequence.size()) return sequence[index];
    throw std::invalid_argument("'" + where + "' has " + std::to_string(sequence.size()) + " elements, no element " +
                                segment);
  }
  throw std::invalid_argument("'" + where + "' has no element named '" + segment + "'" +
                              (names.empty() ? std::string(" (its elements have no names: use an index)")
                                             : "; its elements are [" + text::join(names, ", ") + "]"));
}

// A plain scalar ends at the first character that cannot be part of a number in flow or
// block style.
std::size_t scalar_length(const std::string& text, std::size_t offset) {
  std::size_t end = offset;
  while (end < text.size()) {
    const char c = text[end];
    if (c == ',' || c == ']' || c == '}' || c == '#' || c == ' ' || c == '\t' || c == '\n' || c == '\r') break;
    ++end;
  }
  return end - offset;
}

}  // namespace

std::string shortest_decimal(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("shortest_decimal: not a finite number");
  char buffer[64];
  const auto [ptr, ec] = std::to_chars(buffer, buffer + sizeof buffer, value);
  if (ec != std::errc()) throw std::invalid_argument("shortest_decimal: cannot write the number");
  std::string s(buffer, ptr);
  // YAML 1.2's core schema reads "1e-05" as a number, but a bare "1" inside a key that a
  // reader takes as a float stays a number too: nothing more to do.
  return s;
}

namespace {

// The node at `key_path` and where its scalar text stands (with its quotes, if any).
struct Located {
  YAML::Node node;
  int line = 0;
  std::size_t offset = 0, length = 0;
  char quote = 0;  ///< '\'' or '"' for a quoted scalar, 0 for a plain one
};

// The length of the quoted scalar that opens at `offset` (its quotes included), or 0 when it
// does not close: in '...' a quote is written '', in "..." a backslash escapes.
std::size_t quoted_length(const std::string& text, std::size_t offset) {
  const char quote = text[offset];
  for (std::size_t i = offset + 1; i < text.size(); ++i) {
    if (quote == '"' && text[i] == '\\') {
      ++i;
    } else if (text[i] == quote) {
      if (quote == '\'' && i + 1 < text.size() && text[i + 1] == '\'') {
        ++i;
        continue;
      }
      return i + 1 - offset;
    }
  }
  return 0;
}

enum class Quoting { kPlainOnly, kPlainOrQuoted };

Located locate(const std::string& task_text, const std::string& key_path, Quoting quoting = Quoting::kPlainOnly) {
  const std::vector<std::string> segments = split_path(key_path);
  YAML::Node node;
  try {
    node = YAML::Load(task_text);
  } catch (const YAML::Exception& e) {
    throw std::invalid_argument("the task file is not valid YAML: " + e.msg);
  }
  std::string where;
  for (const std::string& segment : segments) {
    const std::string here = where.empty() ? std::string("<root>") : where;
    if (node.IsMap()) {
      const YAML::Node child = node[segment];
      if (!child) {
        std::vector<std::string> keys;
        for (const auto& entry : node) keys.push_back(entry.first.Scalar());
        throw std::invalid_argument("'" + here + "' has no key '" + segment + "'; its keys are [" +
                                    text::join(keys, ", ") + "]");
      }
      node = child;
    } else if (node.IsSequence()) {
      node = select_element(node, segment, here);
    } else {
      throw std::invalid_argument("'" + here + "' is " + yaml_values::describe(node) + ", not a map or a list: '" +
                                  segment + "' cannot be looked up in it");
    }
    where += (where.empty() ? "" : ".") + segment;
  }
  const bool quoted = node.IsScalar() && yaml_values::is_quoted(node);
  if (!node.IsScalar() || (quoted && quoting == Quoting::kPlainOnly))
    throw std::invalid_argument("'" + key_path + "' is " + yaml_values::describe(node) + ", not a plain scalar");
  Located at;
  at.node = node;
  const YAML::Mark mark = node.Mark();
  if (mark.pos < 0 || static_cast<std::size_t>(mark.pos) >= task_text.size())
    throw std::invalid_argument("'" + key_path + "': the value has no place in the text");
  at.offset = static_cast<std::size_t>(mark.pos);
  at.line = mark.line + 1;
  if (quoted) {
    // "a b" or 'a b', in block or flow style: the whole token with its quotes is the value.
    at.quote = task_text[at.offset];
    at.length = at.quote == '"' || at.quote == '\'' ? quoted_length(task_text, at.offset) : 0;
    if (at.length == 0)
      throw std::invalid_argument("'" + key_path + "': the quoted value '" + node.Scalar() +
                                  "' is not a quoted string at its place in the text");
    return at;
  }
  at.length = scalar_length(task_text, at.offset);
  // The text at the mark must be the scalar itself (a plain scalar without spaces).
  if (task_text.compare(at.offset, at.length, node.Scalar()) != 0)
    throw std::invalid_argument("'" + key_path + "': the value '" + node.Scalar() +
                                "' is not one word at its place in the text");
  return at;
}

std::string apply_edits(const std::string& task_text, std::vector<std::pair<Located, std::string>> edits) {
  // From the end of the text, so that earlier offsets stay valid.
  std::sort(edits.begin(), edits.end(), [](const auto& a, const auto& b) { return a.first.offset > b.first.offset; });
  for (std::size_t i = 1; i < edits.size(); ++i)
    if (edits[i].first.offset == edits[i - 1].first.offset)
      throw std::invalid_argument("two key paths name the same value (line " + std::to_string(edits[i].first.line) +
                                  ")");
  std::string out = task_text;
  for (const auto& [where, text] : edits) out.replace(where.offset, where.length, text);
  return out;
}

}  // namespace

TaskValue find_task_value(const std::string& task_text, const std::string& key_path) {
  const Located at = locate(task_text, key_path);
  TaskValue v;
  v.key_path = key_path;
  if (yaml_values::read_number(at.node, v.value) != yaml_values::NumberProblem::kNone)
    throw std::invalid_argument("'" + key_path + "' is " + yaml_values::describe(at.node) + ", not a plain number");
  v.line = at.line;
  v.offset = at.offset;
  v.length = at.length;
  return v;
}

namespace {

// The offset of the '#' that opens the comment on the line of `from` (a '#' after a space or
// a tab, outside a quoted scalar), or npos when the line has none. A quote opens a scalar
// only where one can begin (after a space, a tab, '[', '{' or ','): the apostrophe of
// `note: it's` is part of a plain scalar. Inside "...", a backslash escapes the next
// character; inside '...', '' is a quote (it closes and reopens, to the same effect).
std::size_t comment_on_line(const std::string& text, std::size_t from) {
  char quote = 0;
  for (std::size_t i = from; i < text.size() && text[i] != '\n'; ++i) {
    const char c = text[i];
    const char before = i > 0 ? text[i - 1] : ' ';
    if (quote != 0) {
      if (quote == '"' && c == '\\' && i + 1 < text.size() && text[i + 1] != '\n')
        ++i;  // the escaped character (a line's end stays one)
      else if (c == quote)
        quote = 0;
    } else if ((c == '\'' || c == '"') &&
               (before == ' ' || before == '\t' || before == '[' || before == '{' || before == ',')) {
      quote = c;
    } else if (c == '#' && (before == ' ' || before == '\t')) {
      return i;
    }
  }
  return std::string::npos;
}

// The edits that mark the comments of the lines whose numbers change (ChangedLineComments):
// one per line, at the comment's start, naming each changed number by its key's last segment
// (by its whole key path where two on the line share it) with its old text.
std::vector<std::pair<Located, std::string>> comment_marks(const std::string& task_text,
                                                           const std::vector<std::pair<std::string, double>>& values) {
  struct Changed {
    std::size_t offset;
    std::string key_path, name, old_text;
  };
  std::vector<std::pair<std::size_t, std::vector<Changed>>> lines;  // comment offset, its line's changes
  for (const auto& [key_path, value] : values) {
    const TaskValue old = find_task_value(task_text, key_path);
    if (old.value == value) continue;
    const std::size_t hash = comment_on_line(task_text, old.offset + old.length);
    if (hash == std::string::npos) continue;
    const auto line = std::find_if(lines.begin(), lines.end(), [&](const auto& l) { return l.first == hash; });
    Changed changed{old.offset, key_path, split_path(key_path).back(), task_text.substr(old.offset, old.length)};
    if (line == lines.end())
      lines.push_back({hash, {changed}});
    else
      line->second.push_back(changed);
  }
  std::vector<std::pair<Located, std::string>> edits;
  for (auto& [hash, changes] : lines) {
    const bool space = hash + 1 < task_text.size() && task_text[hash + 1] == ' ';
    const std::size_t start = hash + (space ? 2 : 1);
    if (task_text.compare(start, 12, "(tuned from ") == 0 || task_text.compare(start, 8, "(tuned: ") == 0) continue;
    std::sort(changes.begin(), changes.end(), [](const Changed& a, const Changed& b) { return a.offset < b.offset; });
    std::string mark = "(tuned: ";
    for (std::size_t i = 0; i < changes.size(); ++i) {
      const bool shared = std::count_if(changes.begin(), changes.end(),
                                        [&](const Changed& c) { return c.name == changes[i].name; }) > 1;
      mark += (i > 0 ? ", " : "") + (shared ? changes[i].key_path : changes[i].name) + " from " + changes[i].old_text;
    }
    mark += ")";
    Located at;
    at.offset = start;
    at.length = 0;
    const bool text_follows = start < task_text.size() && task_text[start] != '\n' && task_text[start] != '\r';
    edits.emplace_back(at, (space ? "" : " ") + mark + (text_follows ? " " : ""));
  }
  return edits;
}

}  // namespace

std::string replace_task_values(const std::string& task_text, const std::vector<std::pair<std::string, double>>& values,
                                ChangedLineComments comments) {
  std::vector<std::pair<Located, std::string>> edits;
  std::set<std::string> seen;
  for (const auto& [key_path, value] : values) {
    if (!seen.insert(key_path).second) throw std::invalid_argument("key path '" + key_path + "' is given twice");
    if (!std::isfinite(value)) throw std::invalid_argument("'" + key_path + "': the new value is not finite");
    find_task_value(task_text, key_path);  // a number is what is replaced
    edits.emplace_back(locate(task_text, key_path), shortest_decimal(value));
  }
  if (comments == ChangedLineComments::kMarkTunedFrom)
    for (auto& mark : comment_marks(task_text, values)) edits.push_back(std::move(mark));
  return apply_edits(task_text, std::move(edits));
}

std::string find_task_word(const std::string& task_text, const std::string& key_path) {
  return locate(task_text, key_path, Quoting::kPlainOrQuoted).node.Scalar();
}

namespace {

// `word` as a scalar quoted with `quote`, which reads back as `word`.
std::string quoted(const std::string& word, char quote) {
  std::string out(1, quote);
  for (const char c : word) {
    if (quote == '\'' && c == '\'') out += '\'';
    if (quote == '"' && (c == '"' || c == '\\')) out += '\\';
    out += c;
  }
  return out + quote;
}

}  // namespace

std::string replace_task_words(const std::string& task_text,
                               const std::vector<std::pair<std::string, std::string>>& words) {
  std::vector<std::pair<Located, std::string>> edits;
  std::set<std::string> seen;
  for (const auto& [key_path, word] : words) {
    if (!seen.insert(key_path).second) throw std::invalid_argument("key path '" + key_path + "' is given twice");
    const Located at = locate(task_text, key_path, Quoting::kPlainOrQuoted);
    if (at.quote != 0) {
      // Quoted stays quoted, in the same style: a file name with a space keeps working.
      if (word.empty() || word.find_first_of("\n\r") != std::string::npos)
        throw std::invalid_argument("'" + key_path + "': '" + word + "' is not one line of text");
      edits.emplace_back(at, quoted(word, at.quote));
      continue;
    }
    if (word.empty() || word.find_first_of(" \t\n\r,[]{}#:\"'") != std::string::npos)
      throw std::invalid_argument("'" + key_path + "': '" + word + "' is not one plain word");
    edits.emplace_back(at, word);
  }
  return apply_edits(task_text, std::move(edits));
}

}  // namespace quatasc::study
