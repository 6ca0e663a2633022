# zmpctl_warnings(<target>): warnings on, -Werror on our own code (ZMPCTL_WERROR, on in CI).
# The sanitizers are global: cmake/ZmpctlSanitizers.cmake.
function(zmpctl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor)
  if(ZMPCTL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()
