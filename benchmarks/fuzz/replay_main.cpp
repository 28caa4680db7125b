// Replay + seeded mutation driver: the libFuzzer target's LLVMFuzzerTestOneInput, fed by
// a plain main() so that every compiler (gcc in the normal build) runs it under ctest.
//
//   fuzz_replay_<target> [--mutations N] [--seed S] PATH...
//
// Feeds every file under each PATH (a file or a folder), then N byte-level mutations of
// them drawn with std::mt19937_64(S): bit flips, byte changes, insertions and deletions,
// chunk duplication, splices of two inputs, and tokens that parsers get wrong (NaN, huge
// numbers, brackets, anchors, a NUL). The run is deterministic: a failure names the
// mutation index, and `--seed S --mutations <index+1>` reproduces it. An exception the
// target does not document escapes into main: the input is written to
// fuzz-failure-<target>.bin in the working folder and the exit code is 1. A crash or a
// sanitizer report ends the process as usual (ctest sees it).

#include "fuzz_target.hpp"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

using Bytes = std::string;

const std::string kTokens[] = {"nan",
                               "NaN",
                               ".nan",
                               ".inf",
                               "-.inf",
                               "inf",
                               "-inf",
                               "1e308",
                               "-1e308",
                               "1e400",
                               "-1e400",
                               "4.9e-324",
                               "0",
                               "-1",
                               "-0",
                               "2147483648",
                               "9223372036854775808",
                               "99999999999999999999",
                               "[",
                               "]",
                               "{",
                               "}",
                               ": ",
                               "- ",
                               "\n",
                               "\r\n",
                               "\t",
                               "&a ",
                               "*a",
                               "!!str ",
                               "\"",
                               "'",
                               "#",
                               "\xEF\xBB\xBF",
                               std::string("\0", 1),
                               "~",
                               "null",
                               "true",
                               "x",
                               "all: [",
                               "not: {",
                               "name: ",
                               "states:\n",
                               "P 1\n",
                               "A 2\n"};

Bytes mutate(const Bytes& input, const std::vector<Bytes>& corpus, std::mt19937_64& rng) {
  Bytes b = input;
  const auto pick = [&](std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 7) {
      case 0:  // flip a bit
        if (!b.empty()) b[pick(b.size())] ^= static_cast<char>(1u << (rng() % 8));
        break;
      case 1:  // change a byte
        if (!b.empty()) b[pick(b.size())] = static_cast<char>(rng() & 0xFF);
        break;
      case 2:  // insert a byte
        b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), static_cast<char>(rng() & 0xFF));
        break;
      case 3:  // delete a chunk
        if (!b.empty()) {
          const std::size_t at = pick(b.size());
          b.erase(at, 1 + pick(std::min<std::size_t>(64, b.size() - at)));
        }
        break;
      case 4: {  // duplicate a chunk
        if (b.empty()) break;
        const std::size_t at = pick(b.size());
        const Bytes chunk = b.substr(at, 1 + pick(64));
        b.insert(pick(b.size() + 1), chunk);
        break;
      }
      case 5: {  // insert or overwrite with a token
        const std::string& token = kTokens[pick(std::size(kTokens))];
        const std::size_t at = pick(b.size() + 1);
        if (rng() % 2 == 0 || at == b.size()) {
          b.insert(at, token);
        } else {
          // Replace the rest of the "word" at `at` (up to a separator) with the token.
          std::size_t end = at;
          while (end < b.size() && b[end] != ' ' && b[end] != '\n' && b[end] != ',' && b[end] != ']') ++end;
          b.replace(at, end - at, token);
        }
        break;
      }
      default: {  // splice with another corpus input
        const Bytes& other = corpus[pick(corpus.size())];
        if (other.empty()) break;
        b = b.substr(0, pick(b.size() + 1)) + other.substr(pick(other.size()));
        break;
      }
    }
  }
  constexpr std::size_t kMaxInput = 1u << 20;
  if (b.size() > kMaxInput) b.resize(kMaxInput);
  return b;
}

void run_one(const Bytes& input, const std::string& what) {
  try {
    LLVMFuzzerTestOneInput(reinterpret_cast<const std::uint8_t*>(input.data()), input.size());
  } catch (const std::exception& e) {
    const std::string out = std::string("fuzz-failure-") + quatasc::fuzz::kTargetName + ".bin";
    std::ofstream(out, std::ios::binary) << input;
    std::cerr << "fuzz_replay_" << quatasc::fuzz::kTargetName << ": " << what
              << ": an undocumented exception escaped: " << e.what() << " (input written to " << out << ")\n";
    std::exit(1);
  }
}

}  // namespace

int main(int argc, char** argv) {
  long mutations = 0;
  unsigned long long seed = 1;
  std::vector<fs::path> paths;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--mutations" || a == "--seed") && i + 1 < argc) {
      const std::string v = argv[++i];
      char* end = nullptr;
      const unsigned long long n = std::strtoull(v.c_str(), &end, 10);
      if (end == v.c_str() || *end != '\0') {
        std::cerr << "fuzz_replay: " << a << ": expected a non-negative integer, got '" << v << "'\n";
        return 2;
      }
      if (a == "--mutations")
        mutations = static_cast<long>(n);
      else
        seed = n;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "usage: fuzz_replay_" << quatasc::fuzz::kTargetName << " [--mutations N] [--seed S] PATH...\n";
      return 2;
    } else {
      paths.emplace_back(a);
    }
  }
  std::vector<fs::path> files;
  for (const fs::path& p : paths) {
    std::error_code ec;
    if (fs::is_directory(p, ec)) {
      for (const auto& e : fs::recursive_directory_iterator(p))
        if (e.is_regular_file()) files.push_back(e.path());
    } else if (fs::is_regular_file(p, ec)) {
      files.push_back(p);
    } else {
      std::cerr << "fuzz_replay: " << p.string() << ": no such file or folder\n";
      return 2;
    }
  }
  std::sort(files.begin(), files.end());  // the mutation sequence must not depend on directory order
  std::vector<Bytes> corpus;
  for (const fs::path& f : files) {
    std::ifstream in(f, std::ios::binary);
    corpus.emplace_back(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    run_one(corpus.back(), f.string());
  }
  if (corpus.empty()) corpus.emplace_back();
  std::mt19937_64 rng(seed);
  for (long k = 0; k < mutations; ++k) {
    const Bytes input = mutate(corpus[static_cast<std::size_t>(rng() % corpus.size())], corpus, rng);
    run_one(input, "mutation " + std::to_string(k) + " (seed " + std::to_string(seed) + ")");
  }
  std::printf("fuzz_replay_%s: %zu corpus inputs and %ld mutations (seed %llu): no undocumented exception\n",
              quatasc::fuzz::kTargetName, files.size(), mutations, seed);
  return 0;
}
