#version 330 core
// Writes the three render targets of one pass: colour, linear z-depth along the optical axis
// (metres) and the part id. The projection puts camera z in clip w, so z = 1 / gl_FragCoord.w
// exactly, with no varying to interpolate.

in vec3 v_color;
#ifdef GOS_TEXTURED
in vec2 v_uv;
uniform sampler2D u_texture;
#endif

uniform uint u_part_id;

layout(location = 0) out vec4 out_color;
layout(location = 1) out float out_depth_m;
layout(location = 2) out uint out_part_id;

void main() {
  vec3 color = v_color;
#ifdef GOS_TEXTURED
  // Texture rows are stored top first; mesh uvs have v = 0 at the bottom.
  color *= texture(u_texture, vec2(v_uv.x, 1.0 - v_uv.y)).rgb;
#endif
  out_color = vec4(clamp(color, 0.0, 1.0), 1.0);
  out_depth_m = 1.0 / gl_FragCoord.w;
  out_part_id = u_part_id;
}
