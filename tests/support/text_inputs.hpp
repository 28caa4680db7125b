#pragma once
/// \file
/// Helpers of the tests that feed a parser a text (task files, `.qp` files) and read its
/// error: what the parser threw, and a text with one piece replaced.

#include <gtest/gtest.h>

#include <string>

namespace quatasc::test {

/// The what() of the `Error` that `parse()` throws, or "no error" if it returns.
template <class Error, class Parse>
std::string error_of(Parse&& parse) {
  try {
    parse();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

/// `text` with its first `from` replaced by `to`; a `from` not in `text` fails the test
/// (a test that edits nothing would check the unedited text).
inline std::string replace_first(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return text;
  return text.replace(at, from.size(), to);
}

}  // namespace quatasc::test
