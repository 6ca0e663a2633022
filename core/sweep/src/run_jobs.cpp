// `zmpctl sweep --jobs N`: the runs on this machine (sweep/sweep.hpp).
#include <thread>

#include "zmpctl/host/runner.hpp"
#include "zmpctl/sweep/sweep.hpp"

namespace zmpctl::sweep {

int run_with_jobs(Sweep& sweep, std::size_t jobs) {
  Pool pool(sweep.context(), jobs);
  const auto& todo = sweep.todo();
  std::size_t next = 0;
  while (next < todo.size() || pool.running() > 0) {
    if (Runner::stop_flag().load()) {
      pool.stop_all();
      return sweep.finish(true, std::to_string(jobs) + " jobs");
    }
    while (!pool.full() && next < todo.size()) pool.start(sweep.plan().runs[todo[next++]]);
    for (const RunRecord& r : pool.poll()) sweep.record(r);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return sweep.finish(false, std::to_string(jobs) + " jobs");
}

}  // namespace zmpctl::sweep
