# Benchmarks: print their figures and the machine they ran on (not part of the test suite).
add_executable(policy_forward policy_forward.cc)
target_link_libraries(policy_forward PRIVATE gos_policy gos_warnings)
