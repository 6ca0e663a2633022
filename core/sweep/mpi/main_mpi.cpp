// zmpctl-sweep-mpi SPEC.json [--out DIR] [--resume] [--keep-runs] [--set K=V]...: the runs of a
// sweep distributed over the ranks of an MPI job (Boost.MPI over the system's OpenMPI). Rank 0
// hands out run indices one at a time as ranks ask (a run that falls ends early, so a static split
// would be unbalanced), gathers the result rows and writes the same outputs as `zmpctl sweep`;
// every rank, rank 0 included, executes one run at a time as a `zmpctl run` child process of the
// zmpctl beside this executable. Separate from zmpctl so that the plain command never links MPI.
#include <boost/mpi/communicator.hpp>
#include <boost/mpi/environment.hpp>
#include <boost/mpi/collectives/broadcast.hpp>
#include <boost/serialization/string.hpp>

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <csignal>
#include <iostream>
#include <optional>
#include <thread>

#include "child_process.hpp"
#include "zmpctl/host/provenance.hpp"
#include "zmpctl/host/runner.hpp"
#include "zmpctl/sweep/sweep.hpp"

namespace {

namespace mpi = boost::mpi;
using namespace zmpctl;
using namespace zmpctl::sweep;

enum Tag : int { kReady = 1, kResult = 2, kWork = 3 };
constexpr long kNoMoreWork = -1;

extern "C" void on_signal(int) { Runner::stop_flag().store(true); }

std::string encode(const RunRecord& r) {
  const RunOutcome& o = r.outcome;
  return nlohmann::json{{"index", r.index}, {"id", r.id},           {"started", o.started},        {"exited", o.exited},
                        {"code", o.code},   {"signal", o.signal},   {"timed_out", o.timed_out},    {"wall_s", o.wall_s},
                        {"error", o.error}, {"metrics", r.metrics}, {"loop_wall_s", r.loop_wall_s}}
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

RunRecord decode(const std::string& s) {
  const auto j = nlohmann::json::parse(s);
  RunRecord r;
  r.index = j["index"];
  r.id = j["id"];
  r.outcome.started = j["started"];
  r.outcome.exited = j["exited"];
  r.outcome.code = j["code"];
  r.outcome.signal = j["signal"];
  r.outcome.timed_out = j["timed_out"];
  r.outcome.wall_s = j["wall_s"];
  r.outcome.error = j["error"];
  r.metrics = j["metrics"].get<std::vector<std::string>>();
  r.loop_wall_s = j["loop_wall_s"];
  return r;
}

/// Rank 0: hand out, gather, run its own share.
int master(mpi::communicator& world, Sweep& sw) {
  Pool pool(sw.context(), 1);
  const auto& todo = sw.todo();
  std::size_t next = 0;
  int active = world.size() - 1;
  bool stopping = false;
  auto stop_deadline = std::chrono::steady_clock::time_point::max();
  while (true) {
    if (!stopping && Runner::stop_flag().load()) {
      stopping = true;
      pool.stop_all();
      stop_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    }
    if (!stopping) {
      if (!pool.full() && next < todo.size()) pool.start(sw.plan().runs[todo[next++]]);
      for (const RunRecord& r : pool.poll()) sw.record(r);
    }
    while (auto st = world.iprobe(mpi::any_source, mpi::any_tag)) {
      std::string msg;
      world.recv(st->source(), st->tag(), msg);
      if (st->tag() == kResult && !msg.empty() && !stopping) sw.record(decode(msg));
      const long work = !stopping && next < todo.size() ? static_cast<long>(todo[next++]) : kNoMoreWork;
      world.send(st->source(), kWork, work);
      if (work == kNoMoreWork) --active;
    }
    if (active == 0 && (stopping || (next >= todo.size() && pool.running() == 0))) break;
    if (stopping && std::chrono::steady_clock::now() > stop_deadline) break;  // a rank that does not answer
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return sw.finish(stopping, std::to_string(world.size()) + " MPI ranks");
}

/// Ranks 1..: ask for a run, execute it, send its row, ask again.
void worker(mpi::communicator& world, Sweep& sw) {
  Pool pool(sw.context(), 1);
  world.send(0, kReady, std::string());
  while (true) {
    long index = kNoMoreWork;
    world.recv(0, kWork, index);
    if (index == kNoMoreWork) return;
    pool.start(sw.plan().runs.at(static_cast<std::size_t>(index)));
    std::optional<RunRecord> done;
    while (!done) {
      if (Runner::stop_flag().load()) {
        pool.stop_all();
        break;
      }
      for (auto& r : pool.poll()) done = std::move(r);
      if (!done) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    world.send(0, kResult, done ? encode(*done) : std::string());
  }
}

/// --handout-benchmark N: rank 0 hands out N runs that do nothing (each worker answers at once
/// with an empty result row), so the time measured is rank 0's hand-out, gathering and row
/// formatting alone: the rate that bounds how many ranks one master can keep busy.
int handout_benchmark(mpi::communicator& world, Sweep& sw, long n) {
  const std::size_t cells = metric_columns(sw.context().joints, sw.context().metrics).size();
  if (world.rank() != 0) {
    while (true) {
      long index = kNoMoreWork;
      world.recv(0, kWork, index);
      if (index == kNoMoreWork) return 0;
      RunRecord r;
      r.index = static_cast<std::size_t>(index);
      r.id = sw.plan().runs[r.index].id;
      r.outcome.started = r.outcome.exited = true;
      r.outcome.code = 0;
      r.metrics.assign(cells, "nan");
      world.send(0, kResult, encode(r));
    }
  }
  if (world.size() < 2) {
    std::cerr << "error: --handout-benchmark needs at least 2 ranks\n";
    return kExitBadInput;
  }
  const auto t0 = std::chrono::steady_clock::now();
  long sent = 0, received = 0;
  std::size_t bytes = 0;
  for (int w = 1; w < world.size() && sent < n; ++w)
    world.send(w, kWork, static_cast<long>(sent++ % static_cast<long>(sw.plan().runs.size())));
  while (received < sent) {
    std::string msg;
    const auto st = world.recv(mpi::any_source, kResult, msg);
    ++received;
    bytes += sw.row(decode(msg)).size();
    if (sent < n) world.send(st.source(), kWork, static_cast<long>(sent++ % static_cast<long>(sw.plan().runs.size())));
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int w = 1; w < world.size(); ++w) world.send(w, kWork, kNoMoreWork);
  std::printf(
      "master hand-out rate: %ld runs handed out and gathered in %.3f s by rank 0 with %d workers: %.0f runs/s (rows "
      "of %zu bytes)\n",
      n, s, world.size() - 1, static_cast<double>(n) / s, n ? bytes / static_cast<std::size_t>(n) : 0);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  mpi::environment env(argc, argv);
  zmpctl::set_command_line(argc, argv);
  mpi::communicator world;
  CLI::App app{"zmpctl-sweep-mpi — the runs of a zmpctl sweep over the ranks of an MPI job"};
  Options o;
  o.executor = "mpi";
  app.add_option("spec", o.spec, "sweep spec (configs/sweeps/*.json)")->required();
  app.add_option("--out", o.out, "output directory (default out/sweep-<spec name>)");
  app.add_flag("--resume", o.resume, "go on with the sweep in --out: skip the runs already in results.csv");
  app.add_flag("--keep-runs", o.keep_runs, "keep every run's folder under runs/ (default: only the failed ones)");
  app.add_option("--set", o.set, "override a value in every run: KEY=VALUE")->take_all();
  long handout = 0;
  app.add_option("--handout-benchmark", handout,
                 "measure rank 0's hand-out rate with N runs that do nothing (bench/sweep_scaling.sh); writes nothing")
      ->check(CLI::PositiveNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = world.rank() == 0 ? app.exit(e) : (e.get_exit_code() == 0 ? 0 : 1);
    return rc == 0 ? 0 : kExitBadInput;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  // The runs are `zmpctl run` of the zmpctl installed beside this executable.
  const std::filesystem::path zmpctl = zmpctl::app::self_executable().parent_path() / "zmpctl";
  std::optional<Sweep> sw;
  int status = 0;
  std::string error;
  try {
    sw.emplace(o, zmpctl);
    if (world.rank() == 0 && handout == 0) sw->open_outputs();
  } catch (const ConfigError& e) {
    status = kExitBadInput;
    for (const auto& i : e.issues()) error += "error: " + i.format() + "\n";
    error += std::to_string(e.issues().size()) + (e.issues().size() == 1 ? " error\n" : " errors\n");
  } catch (const std::exception& e) {
    status = kExitBadInput;
    error = std::string("error: ") + e.what() + "\n";
  }
  int rank0 = status;
  mpi::broadcast(world, rank0, 0);  // every rank stops if rank 0 cannot start
  if (status != 0 || rank0 != 0) {
    if (world.rank() == 0) std::cerr << error;
    return status ? status : rank0;
  }
  if (handout > 0) return handout_benchmark(world, *sw, handout);
  if (world.rank() == 0) {
    std::cout << "zmpctl-sweep-mpi: " << sw->plan().runs.size() << " runs of " << sw->spec().scenario << " ("
              << sw->todo().size() << " to do) on " << world.size() << " ranks, into " << sw->out().string()
              << std::endl;
    return master(world, *sw);
  }
  worker(world, *sw);
  return 0;
}
