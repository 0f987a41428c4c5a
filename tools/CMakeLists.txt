# Developer tools: optional executables that (re)generate checked-in assets.

option(GOS_BUILD_TOOLS "Build the asset generator tools" ON)
if(NOT GOS_BUILD_TOOLS)
  return()
endif()

# Writes the Panda's visual meshes (assets/panda/meshes/*.obj):
#   make_panda_meshes <output folder>
add_executable(make_panda_meshes make_panda_meshes.cc)
target_link_libraries(make_panda_meshes PRIVATE gos_engine gos_warnings)

# Runs the scripted experts over many seeds (no rendering):
#   expert_sweep TASK|all canonical|challenging SEEDS [FIRST_SEED]
add_executable(expert_sweep expert_sweep.cc)
target_link_libraries(expert_sweep PRIVATE gos_scenes gos_warnings)

# Writes the distractors' round visual meshes (assets/objects/meshes/*.obj):
#   make_object_meshes <output folder>
# (the object URDFs themselves come from tools/make_object_urdfs.py)
add_executable(make_object_meshes make_object_meshes.cc)
target_link_libraries(make_object_meshes PRIVATE gos_engine gos_warnings)

# Writes the get_ice_from_fridge cup's open-top visual mesh (assets/tasks/fridge/meshes/):
#   make_fridge_meshes <output folder>
add_executable(make_fridge_meshes make_fridge_meshes.cc)
target_link_libraries(make_fridge_meshes PRIVATE gos_engine gos_warnings)

# Writes a checkpoint without its optimizer state, for shipping (assets/policy/):
#   export_checkpoint IN.ckpt OUT.ckpt [--camera-size PX]
add_executable(export_checkpoint export_checkpoint.cc)
target_link_libraries(export_checkpoint PRIVATE gos_policy gos_warnings nlohmann_json::nlohmann_json)

# Goal parts visible in the heatmap views that own a `parts` segment, now and with the rule
# before (renders, needs EGL):
#   segment_coverage TASK|all canonical|challenging SEEDS [FIRST_SEED]
add_executable(segment_coverage segment_coverage.cc)
target_link_libraries(segment_coverage PRIVATE gos_policy gos_warnings)

# How well a checkpoint fits its own training samples (offline, no augmentation):
#   training_fit CKPT EPISODE_DIR...
add_executable(training_fit training_fit.cc)
target_link_libraries(training_fit PRIVATE gos_policy gos_warnings)

# How well a constant offset from a segment's centroid (no network) would place each keyframe:
#   anchor_oracle CKPT EPISODE_DIR...
add_executable(anchor_oracle anchor_oracle.cc)
target_link_libraries(anchor_oracle PRIVATE gos_policy gos_warnings)

# How constant each keyframe's hand orientation is in the world and in a segment's yaw frame:
#   rotation_oracle CKPT EPISODE_DIR...
add_executable(rotation_oracle rotation_oracle.cc)
target_link_libraries(rotation_oracle PRIVATE gos_policy gos_warnings)
