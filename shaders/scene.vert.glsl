#version 330 core
// Scene geometry: part-frame vertices -> clip space of one camera tile, plus what the fragment
// stage needs for lighting (world frame) and linear depth (camera z, metres).

layout(location = 0) in vec3 in_position_part;
layout(location = 1) in vec3 in_normal_part;
layout(location = 2) in vec4 in_color;
layout(location = 3) in vec2 in_uv;

uniform mat4 u_clip_from_part;
uniform mat4 u_world_from_part;     // rigid: its 3x3 block also maps normals
uniform vec4 u_camera_z_from_part;  // third row of camera_from_part

out vec3 v_position_world;
out vec3 v_normal_world;
out vec4 v_color;
out vec2 v_uv;
out float v_depth_m;

void main() {
  vec4 p_part = vec4(in_position_part, 1.0);
  v_position_world = (u_world_from_part * p_part).xyz;
  v_normal_world = mat3(u_world_from_part) * in_normal_part;
  v_color = in_color;
  v_uv = in_uv;
  v_depth_m = dot(u_camera_z_from_part, p_part);
  gl_Position = u_clip_from_part * p_part;
}
