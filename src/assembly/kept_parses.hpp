#pragma once
// Internal: the last few results of a parse, kept by what was parsed (parsed_tasks.cpp,
// parsed_models.cpp). A sweep or a tune builds one Assembly per run from the same files:
// parsing them once per process and text saves the runs' set-up (docs/performance.md).

#include <cstddef>
#include <list>
#include <mutex>
#include <utility>

namespace quatasc::assembly::detail {

/// Up to `kKept` values, each kept with the key it was parsed from, most recently used
/// first. Thread-safe; a parse runs outside the lock (two threads may parse the same key
/// once each, no harm), and a parse that throws keeps nothing.
template <class Key, class Value, std::size_t kKept = 4>
class KeptParses {
 public:
  template <class Parse>
  Value get(const Key& key, Parse&& parse) {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      for (auto it = kept_.begin(); it != kept_.end(); ++it)
        if (it->first == key) {
          kept_.splice(kept_.begin(), kept_, it);
          return it->second;
        }
    }
    Value value = parse();
    const std::lock_guard<std::mutex> lock(mutex_);
    kept_.emplace_front(key, value);
    if (kept_.size() > kKept) kept_.pop_back();
    return value;
  }

 private:
  std::mutex mutex_;
  std::list<std::pair<Key, Value>> kept_;
};

}  // namespace quatasc::assembly::detail
