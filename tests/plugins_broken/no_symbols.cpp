// A real shared library that exports none of the ABI symbols.
#define ZMPCTL_TEST_EXPORT extern "C" __attribute__((visibility("default")))

ZMPCTL_TEST_EXPORT int zmpctl_test_not_a_plugin_function(void) { return 42; }
