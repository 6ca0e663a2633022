# ZMPCTL_SANITIZE=ON: AddressSanitizer + UndefinedBehaviorSanitizer on every target of the build
# (core, the zmpctl executable, every plugin loaded with dlopen, the test plugins and the test
# executables), so that a plugin runs instrumented inside an instrumented host. Set globally,
# before any target is defined. UBSan findings abort (no recovery): a finding fails the test.
# The test environment carries ASAN_OPTIONS / UBSAN_OPTIONS (tests/CMakeLists.txt).
if(ZMPCTL_SANITIZE)
  set(zmpctl_sanitize_flags -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_compile_options(${zmpctl_sanitize_flags})
  add_link_options(-fsanitize=address,undefined)
  message(STATUS "zmpctl: building with AddressSanitizer and UBSan (ZMPCTL_SANITIZE)")
endif()
