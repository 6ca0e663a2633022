// zmpctl-sweep-mpi under `mpirun -np 2` on this machine gives the same results.csv (wall-time
// columns aside) as `zmpctl sweep --jobs 1`: the runs, their draws and their rows do not depend
// on how many ranks execute them. Built only with the MPI build (tests/CMakeLists.txt reports the
// case as skipped otherwise).
#include <doctest/doctest.h>

#include "sweep_test_helpers.hpp"

#ifdef ZMPCTL_SWEEP_MPI

TEST_SUITE("sweep") {
  TEST_CASE("sweep: mpirun -np 2 zmpctl-sweep-mpi gives the results of --jobs 1") {
    using namespace zmpctl::test::sweep;
    const auto dir = zmpctl::test::temp_dir("sweep-mpi");
    const nlohmann::json s = {
        {"scenario", scenario("balance.json")},
        {"backends", {"ode"}},
        {"set", {{"run.duration_s", 0.2}}},
        {"grid", {{"environment.slope_rad", {{"from", -0.1}, {"to", 0.1}, {"n", 3}}}}},
        {"random", {{"samples", 2}, {"params", {{"actuator.torque_limit_nm.ankle", {{"uniform", {15, 20}}}}}}}},
        {"seed", 5}};
    const auto spec = write_spec(dir, s);
    REQUIRE(zmpctl::test::run_command(zmpctl_bin() + " sweep " + spec.string() + " --jobs 1 --out " +
                                      (dir / "jobs").string()) == 0);
    const std::string mpi_bin = zmpctl::test::binary_path("bin/zmpctl-sweep-mpi").string();
    std::string out;
    const int rc = zmpctl::test::run_command(
        "OMPI_MCA_btl_vader_single_copy_mechanism=none mpirun --oversubscribe --allow-run-as-root -np 2 " + mpi_bin +
            " " + spec.string() + " --out " + (dir / "mpi").string(),
        &out);
    CAPTURE(out);
    REQUIRE(rc == 0);
    const auto a = results_without_wall_time(dir / "jobs" / "results.csv");
    const auto b = results_without_wall_time(dir / "mpi" / "results.csv");
    REQUIRE(a.size() == 7);
    CHECK(a == b);
    const auto sj = nlohmann::json::parse(read_file(dir / "mpi" / "sweep.json"));
    CHECK(sj["executor"]["kind"] == "mpi");
    CHECK(sj["executor"]["workers"] == "2 MPI ranks");
    CHECK(sj["totals"]["done_now"] == 6);
  }

}  // TEST_SUITE

#endif
