# gos_policy: the GoS network, training, evaluation, trace (issue 4 and 5). Until those land
# it is an interface target so that the dependency chain engine <- scenes <- policy <- studio
# already exists.
add_library(gos_policy INTERFACE)
target_link_libraries(gos_policy INTERFACE gos_scenes)
