// A complete plugin that needs a function no library provides. Loaded with RTLD_NOW the
// failure appears at load time ("undefined symbol: ..."), not at the first call.
#include "dummy_law.hpp"

extern "C" int zmpctl_test_function_that_does_not_exist(void);

namespace {
class NeedyLaw : public zmpctl::test::DummyLaw {
 public:
  explicit NeedyLaw(const nlohmann::json& params) : DummyLaw(params) {
    value_ = zmpctl_test_function_that_does_not_exist();
  }

 private:
  int value_ = 0;
};
constexpr zmpctl_plugin_descriptor kDescriptor = zmpctl::test::dummy_descriptor("undefined_symbol");
}  // namespace

ZMPCTL_PLUGIN(zmpctl::ControlLaw, NeedyLaw, kDescriptor)
