// A study against the installed package (find_package(quatasc COMPONENTS study)): a
// two-seed sweep of the installed e-stop task with the documented API, and its report.
// Exits non-zero unless both draws insert the button and the report's files are written.
//
//   consumer_study <prefix>/share/quatasc/tasks/estop_insertion.yaml <out_dir>

#include <quatasc/study/study.hpp>

#include <cstdio>
#include <exception>
#include <filesystem>

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: consumer_study <estop_insertion.yaml> <out_dir>\n");
    return 2;
  }
  try {
    quatasc::study::Sweep s = quatasc::study::Sweep::standard();
    s.task_file = argv[1];
    s.solvers = {"active_set"};
    s.resolutions = {"paper"};
    s.representations = {"quaternion"};
    s.seeds = 2;
    s.first_seed = 1001;
    s.validate();
    quatasc::study::RunPolicy policy;
    policy.jobs = 2;
    const quatasc::study::Results r = quatasc::study::run(s, policy);
    quatasc::study::write_report(r, argv[2]);
    if (r.runs.size() != 2 || r.cells.size() != 1 || r.cells[0].successes != 2) {
      std::fprintf(stderr, "consumer_study: expected 2 successful runs in 1 cell, got %zu runs, %d successes\n",
                   r.runs.size(), r.cells.empty() ? 0 : r.cells[0].successes);
      return 1;
    }
    const double cycle = r.cells[0].metric("cycle_time_s");
    if (!(cycle > 5.0 && cycle < 60.0)) {
      std::fprintf(stderr, "consumer_study: median cycle time %.3f s is not a plausible insertion\n", cycle);
      return 1;
    }
    for (const char* f : {"compare.csv", "compare.md", "compare.json"})
      if (!std::filesystem::exists(std::filesystem::path(argv[2]) / f)) {
        std::fprintf(stderr, "consumer_study: %s/%s not written\n", argv[2], f);
        return 1;
      }
    std::printf("consumer_study: 2/2 inserted, median cycle time %.2f s, report in %s\n", cycle, argv[2]);
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer_study: %s\n", e.what());
    return 1;
  }
}
