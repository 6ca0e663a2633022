// Interpolator "hold" through the real loader.
#include <doctest/doctest.h>

#include "interp_test_helpers.hpp"
#include "plugin_schema_check.hpp"

TEST_CASE("hold: descriptor and schema") { zmpctl::test::check_plugin_descriptor("hold", "interpolator"); }

TEST_CASE("hold: keeps the entry value with zero rate; finished after duration_s") {
  auto in = zmpctl::test::make_interpolator("hold", {{"duration_s", 1.0}});
  in->start(2.0, 0.3398);
  for (double t : {2.0, 2.5, 3.0, 100.0}) {
    CHECK(in->sample(t).value == 0.3398);
    CHECK(in->sample(t).rate == 0.0);
  }
  CHECK_FALSE(in->finished(2.99));
  CHECK(in->finished(3.0));
  auto immediate = zmpctl::test::make_interpolator("hold", nlohmann::json::object());
  immediate->start(1.0, -2.0);
  CHECK(immediate->finished(1.0));
  CHECK(immediate->sample(5.0).value == -2.0);
}
