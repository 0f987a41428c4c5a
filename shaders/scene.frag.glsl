#version 330 core
// Writes the three render targets of one pass: lit colour, linear z-depth (metres) and the
// part id. Lighting: key + fill directional lights, a weak headlight and a hemispheric ambient
// (world z up), times a small per-part tint so that neighbouring parts stay distinguishable.

in vec3 v_position_world;
in vec3 v_normal_world;
in vec4 v_color;
in vec2 v_uv;
in float v_depth_m;

uniform uint u_part_id;
uniform vec3 u_tint;
uniform vec3 u_camera_position_world;
uniform bool u_use_texture;
uniform sampler2D u_texture;

layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth_m;
layout(location = 2) out uint out_part_id;

const vec3 kKeyDirection = vec3(0.363576, 0.272682, 0.890762);    // normalize(0.4, 0.3, 0.98)
const vec3 kFillDirection = vec3(-0.615166, -0.738200, 0.276825);  // normalize(-0.5, -0.6, 0.225)
const float kKey = 0.62;
const float kFill = 0.22;
const float kHeadlight = 0.12;
const float kSky = 0.34;
const float kGround = 0.16;

void main() {
  vec3 to_camera = normalize(u_camera_position_world - v_position_world);
  vec3 n = normalize(v_normal_world);
  // Two-sided: meshes from files do not always wind consistently.
  if (dot(n, to_camera) < 0.0) n = -n;
  vec4 albedo = v_color;
  if (u_use_texture) {
    // Texture rows are stored top first; mesh uvs have v = 0 at the bottom.
    albedo *= texture(u_texture, vec2(v_uv.x, 1.0 - v_uv.y));
  }
  float ambient = mix(kGround, kSky, 0.5 + 0.5 * n.z);
  float light = ambient + kKey * max(dot(n, kKeyDirection), 0.0) +
                kFill * max(dot(n, kFillDirection), 0.0) +
                kHeadlight * max(dot(n, to_camera), 0.0);
  out_color = vec4(clamp(albedo.rgb * u_tint * light, 0.0, 1.0), 1.0);
  out_depth_m = v_depth_m;
  out_part_id = u_part_id;
}
