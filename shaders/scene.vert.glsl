#version 330 core
// Scene geometry: part-frame vertices -> clip space of one camera tile, lit per vertex.
// Per-vertex (Gouraud) lighting keeps the varyings to a colour (and uv when textured): on
// llvmpipe the per-triangle setup cost grows with every interpolated component.
//
// Lighting, world z up: key + fill directional lights, a weak headlight and a hemispheric
// ambient, times a small per-part tint so that neighbouring parts stay distinguishable.

layout(location = 0) in vec3 in_position_part;
layout(location = 1) in vec3 in_normal_part;
layout(location = 2) in vec4 in_color;
#ifdef GOS_TEXTURED
layout(location = 3) in vec2 in_uv;
out vec2 v_uv;
#endif

uniform mat4 u_clip_from_part;
uniform mat4 u_world_from_part;  // rigid: its 3x3 block also maps normals
uniform vec3 u_camera_position_world;
uniform vec3 u_tint;

out vec3 v_color;

const vec3 kKeyDirection = vec3(0.363576, 0.272682, 0.890762);    // normalize(0.4, 0.3, 0.98)
const vec3 kFillDirection = vec3(-0.615166, -0.738200, 0.276825);  // normalize(-0.5, -0.6, 0.225)
const float kKey = 0.62;
const float kFill = 0.22;
const float kHeadlight = 0.12;
const float kSky = 0.34;
const float kGround = 0.16;

void main() {
  vec4 p_part = vec4(in_position_part, 1.0);
  vec3 p_world = (u_world_from_part * p_part).xyz;
  vec3 n = normalize(mat3(u_world_from_part) * in_normal_part);
  vec3 to_camera = normalize(u_camera_position_world - p_world);
  // Two-sided: open meshes are seen from both sides.
  if (dot(n, to_camera) < 0.0) n = -n;
  float ambient = mix(kGround, kSky, 0.5 + 0.5 * n.z);
  float light = ambient + kKey * max(dot(n, kKeyDirection), 0.0) +
                kFill * max(dot(n, kFillDirection), 0.0) +
                kHeadlight * max(dot(n, to_camera), 0.0);
  v_color = in_color.rgb * u_tint * light;
#ifdef GOS_TEXTURED
  v_uv = in_uv;
#endif
  gl_Position = u_clip_from_part * p_part;
}
