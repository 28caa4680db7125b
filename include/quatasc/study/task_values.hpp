#pragma once
/// \file
/// Numbers in a task file's text, named by their key path: read one, or write a copy of the
/// text with some of them replaced and every other byte (comments, layout) kept. The tuner
/// (tune.hpp) edits task files this way, so a tuned task file reads as its source does; in
/// the tuned file it writes, the comments beside changed numbers say what they were.
///
/// A key path is the keys from the document's root, joined by '.': a map's key selects its
/// value; in a sequence, a segment selects the element whose `name` is that segment, or,
/// when it is a whole number, the element of that (0-based) index. For example
/// `states.reorient.outputs.wx.gain`, `gains.z.force`, `states.search.guards.0.when.force.above`.

#include <string>
#include <utility>
#include <vector>

namespace quatasc::study {

/// One number of a task text, where it stands.
struct TaskValue {
  std::string key_path;
  double value = 0.0;      ///< as the text writes it
  int line = 0;            ///< 1-based line of the number in the text
  std::size_t offset = 0;  ///< byte offset of its first character
  std::size_t length = 0;  ///< its characters in the text
};

/// The number at `key_path` in `task_text`. Throws std::invalid_argument when the path names
/// nothing (saying which segment was not found and what there is instead), or names a value
/// that is not a plain number (a map, a list, a quoted string, `hold`, ...).
TaskValue find_task_value(const std::string& task_text, const std::string& key_path);

/// What replace_task_values() does with the end-of-line comment of a line whose number it
/// changes. A comment written for the old value may describe it ("# 20 mm/s up" beside a tuned
/// 0.1 m/s), so a tuned task file marks it with the number the source had, named by its key's
/// last segment (its whole key path where two on the line share one): "# (tuned: velocity
/// from 0.02) 20 mm/s up", "# (tuned: position from 2.0, force from 5.0e-4) ...". A comment
/// that already begins with a mark ("(tuned: " or "(tuned from ") keeps it as it is: the file
/// was tuned before, and the first mark names what the comment was written for. A line
/// without a comment, or whose numbers keep their values, is not marked.
enum class ChangedLineComments {
  kKeep,          ///< every comment as it is (the texts a tune runs)
  kMarkTunedFrom  ///< each changed line's comment marked (the tuned task file a tune writes)
};

/// A copy of `task_text` with the number at each key path replaced by its value, written in
/// the shortest form that reads back as the same double, and the changed lines' comments
/// treated as `comments` says. Throws as find_task_value does, and std::invalid_argument for a
/// non-finite value or a key path given twice.
std::string replace_task_values(const std::string& task_text, const std::vector<std::pair<std::string, double>>& values,
                                ChangedLineComments comments = ChangedLineComments::kKeep);

/// The scalar at `key_path` (a file name, a state name): a plain one-word scalar, or a
/// quoted one ('...' or "...", in block or flow style), as YAML reads it. Throws as
/// find_task_value does (but for quoting).
std::string find_task_word(const std::string& task_text, const std::string& key_path);

/// A copy of `task_text` with the scalar at each key path (a file name, a state name)
/// replaced by `word`. A plain scalar's `word` must be one plain word (no space, quote,
/// comma, bracket, colon or '#'); a quoted scalar stays quoted in its style, `word` escaped
/// for it (one line of text). Throws as find_task_word does.
std::string replace_task_words(const std::string& task_text,
                               const std::vector<std::pair<std::string, std::string>>& words);

/// The shortest decimal text that reads back as `value` (std::to_chars); finite values only.
std::string shortest_decimal(double value);

}  // namespace quatasc::study
