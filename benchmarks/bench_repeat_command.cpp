#include "bench_repeat_command.hpp"

#include <quatasc/assembly/repetition_report.hpp>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace quatasc::programs {

int run_repeated(const assembly::RunOptions& o, const RepeatOptions& r) {
  std::vector<assembly::PoseSeries> series(static_cast<std::size_t>(r.poses));
  // Poses are shared out to the threads; the first error stops the others from starting more.
  std::atomic<int> next{0};
  std::atomic<int> done{0};
  std::mutex error_mutex;
  std::string error;
  const auto t0 = std::chrono::steady_clock::now();
  auto work = [&] {
    for (int p = next++; p < r.poses; p = next++) {
      assembly::RunOptions run = o;
      run.seed = r.first_seed + static_cast<std::uint64_t>(p);
      run.verbose = false;
      try {
        series[static_cast<std::size_t>(p)] = {run.seed, assembly::run_repetitions(run, r.repeat, r.learn, r.settings)};
      } catch (const std::exception& e) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (error.empty()) error = e.what();
        next = r.poses;
      }
      const int n = ++done;
      if (o.verbose) {
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        std::fprintf(stderr, "\r  %d/%d poses, %.0f s", n, r.poses, wall);
      }
    }
  };
  std::vector<std::thread> threads;
  const int jobs = std::max(1, std::min(r.jobs, r.poses));
  for (int j = 0; j < jobs; ++j) threads.emplace_back(work);
  for (std::thread& t : threads) t.join();
  if (o.verbose) std::fprintf(stderr, "\n");
  if (!error.empty()) throw std::runtime_error(error);

  const std::string title = std::string(r.learn ? "learning" : "baseline (no learning)") + ": " +
                            std::to_string(r.poses) + " pose" + (r.poses == 1 ? "" : "s") + " from seed " +
                            std::to_string(r.first_seed) + (o.draw_uncertainty ? " (drawn)" : "") + ", " +
                            std::to_string(r.repeat) + " repetitions";
  const std::string table = o.out_dir.empty() ? assembly::repetition_table(series)
                                              : assembly::write_repetition_report(series, o.out_dir, title);
  std::printf("%s\n%s", title.c_str(), table.c_str());
  if (!o.out_dir.empty())
    std::printf("wrote %s/{repetitions.csv, repetitions.md, cycle_time.png}\n", o.out_dir.c_str());
  int lost = 0;
  for (const assembly::PoseSeries& p : series)
    if (p.repetitions.front().summary.success && !p.repetitions.back().summary.success) ++lost;
  if (lost) std::printf("%d pose(s) inserted in repetition 1 failed in repetition %d\n", lost, r.repeat);
  return lost ? 2 : 0;
}

}  // namespace quatasc::programs
