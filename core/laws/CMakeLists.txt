# zmpctl_law_math: the closed-loop algebra of the paper's laws, header-only -- the ankle law's
# characteristic polynomial and conditions (5)-(7), the weight shift's Jacobian (33)-(36) and
# distribution (38). Shared by the law plugins, the tests and the analysis tools, so that each
# uses the laws' own equations. Internal: not part of the installed SDK.
add_library(zmpctl_law_math INTERFACE)
target_include_directories(zmpctl_law_math INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
