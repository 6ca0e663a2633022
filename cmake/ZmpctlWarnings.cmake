# zmpctl_warnings(<target>): warnings on, -Werror on our own code (ZMPCTL_WERROR).
function(zmpctl_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                           -Wno-sign-conversion -Wnon-virtual-dtor)
  if(ZMPCTL_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ZMPCTL_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()
