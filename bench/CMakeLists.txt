# Benchmarks: print their figures and the machine they ran on (not part of the test suite).
add_executable(policy_forward policy_forward.cc)
target_link_libraries(policy_forward PRIVATE gos_policy gos_warnings)
add_executable(policy_train_step policy_train_step.cc)
target_link_libraries(policy_train_step PRIVATE gos_policy gos_warnings)
add_executable(tokens_per_view tokens_per_view.cc)
target_link_libraries(tokens_per_view PRIVATE gos_policy gos_warnings)
add_executable(training_samples training_samples.cc)
target_link_libraries(training_samples PRIVATE gos_policy gos_warnings)
