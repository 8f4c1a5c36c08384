// The renderer's GLSL sources (OpenGL 4.5 core, llvmpipe through OSMesa).
#include "renderer_impl.hpp"

namespace levelice::render::detail {

// GLSL pieces shared by the programs below (spliced in as string literals)
//  - surface_light: diffuse sun + sky/ground ambient + a small highlight of a
//    surface of colour rgb at p with the unit normal n, highlight ^32 (needs u_eye,
//    u_view_dir, u_persp, u_sun);
//  - water_and_haze: under water a step at the surface, then darker with
//    depth (1 / (1 + a + a^2 / 2) for exp(-a): exp is costly in llvmpipe),
//    and haze with distance (needs u_eye, u_sky, u_fog, u_water).
#define LEVELICE_GLSL_SURFACE_LIGHT \
  "vec3 surface_light(vec3 rgb, vec3 p, vec3 n) {\n" \
  "  vec3 V = normalize(mix(-u_view_dir, u_eye - p, u_persp));\n" \
  "  n = dot(n, V) < 0.0 ? -n : n;\n" \
  "  float diff = max(dot(n, u_sun), 0.0);\n" \
  "  vec3 ambient = mix(vec3(0.40, 0.41, 0.44), vec3(0.66, 0.72, 0.80), 0.5 + 0.5 * n.z);\n" \
  "  float h = max(dot(n, normalize(u_sun + V)), 0.0);\n" \
  "  h *= h; h *= h; h *= h; h *= h; h *= h;\n" \
  "  return rgb * (0.62 * ambient + 0.62 * diff * vec3(1.0, 0.97, 0.92)) + vec3(0.10 * h);\n" \
  "}\n"
#define LEVELICE_GLSL_WATER_AND_HAZE \
  "vec3 water_and_haze(vec3 col, vec3 p) {\n" \
  "  float a = max(-p.z, 0.0) * 0.4;\n" \
  "  float under = p.z < 0.0 ? 0.5 + 0.42 * (1.0 - 1.0 / (1.0 + a + 0.5 * a * a)) : 0.0;\n" \
  "  col = mix(col, u_water, under);\n" \
  "  vec3 d = u_eye - p;\n" \
  "  float q = 1.0 + dot(d, d) * u_fog;\n" \
  "  return mix(u_sky, col, 1.0 / (q * q));\n" \
  "}\n"

const char* const kLitVertex = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec4 a_col;
uniform mat4 u_model;
uniform mat4 u_viewproj;
out vec3 v_pos;
out vec3 v_nrm;
out vec4 v_col;
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  v_pos = w.xyz;
  v_nrm = mat3(u_model) * a_nrm;
  v_col = a_col;
  gl_Position = u_viewproj * w;
}
)";

// The same light as kSolidVertex's, with the water step and haze per vertex too (with
// kFlatFragment): for the tops of floating pieces, flat and above water, on
// which only the highlight and the haze vary, by far under a level across a
// piece; their fragments then only pass the colour on (2 % of the bow
// camera's instructions: llvmpipe's cost of a far piece is mostly its
// rasterization, by the 4x4 blocks its thin triangles cross).
const char* const kVertexLitVertex = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec4 a_col;
uniform mat4 u_model;
uniform mat4 u_viewproj;
uniform vec3 u_eye;
uniform vec3 u_view_dir;
uniform float u_persp;
uniform vec3 u_sun;
uniform vec3 u_sky;
uniform float u_fog;
uniform vec3 u_water;
out vec4 v_col;
)" LEVELICE_GLSL_SURFACE_LIGHT LEVELICE_GLSL_WATER_AND_HAZE R"(
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  vec3 p = w.xyz;
  vec3 n = normalize(mat3(u_model) * a_nrm);
  v_col = vec4(water_and_haze(surface_light(a_col.rgb, p, n), p), 1.0);
  gl_Position = u_viewproj * w;
}
)";

// One specialised fragment program per kind of surface: llvmpipe runs every
// line of a shader on every fragment (a branch on a uniform does not skip
// the untaken side), so a shared "mode" shader costs the sum of all modes.

// ship, ice walls, pieces: diffuse sun + sky/ground ambient + a small
// highlight, fading into the water colour below the surface, haze with
// distance.  The light is worked out per vertex: the walls' quads, the
// pieces' slabs and the ship's boxes have one normal per face, so there it
// is what it was per fragment but for the highlight; the hull's sides are
// smooth-shaded, but diffuse and ambient are linear in the normal, so only
// its length across a face (and the highlight, at most 0.1) differ: the
// split layout at 60 s is 77 dB PSNR from the per-fragment frame.  The water
// step at z = 0 and the haze stay per fragment (faces cross the waterline:
// the step stays sharp).  Per fragment the light was 9 % of the split
// layout's instructions (callgrind, transit at 60 s).
const char* const kSolidVertex = R"(#version 450 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_nrm;
layout(location = 2) in vec4 a_col;
uniform mat4 u_model;
uniform mat4 u_viewproj;
uniform vec3 u_eye;
uniform vec3 u_view_dir;
uniform float u_persp;
uniform vec3 u_sun;
out vec3 v_pos;
out vec4 v_col;
)" LEVELICE_GLSL_SURFACE_LIGHT R"(
void main() {
  vec4 w = u_model * vec4(a_pos, 1.0);
  vec3 p = w.xyz;
  v_pos = p;
  v_col = vec4(surface_light(a_col.rgb, p, normalize(mat3(u_model) * a_nrm)), 1.0);
  gl_Position = u_viewproj * w;
}
)";

const char* const kSolidFragment = R"(#version 450 core
in vec3 v_pos;
in vec4 v_col;
uniform vec3 u_eye;
uniform vec3 u_sky;
uniform float u_fog;
uniform vec3 u_water;
out vec4 o_col;
)" LEVELICE_GLSL_WATER_AND_HAZE R"(
void main() { o_col = vec4(water_and_haze(v_col.rgb, v_pos), 1.0); }
)";

// the intact ice's top: a flat plane, so its lighting is one colour
// (computed once) and only fog varies.  (A snow texture cost more than the
// rest of the frame in llvmpipe's sampler.)
const char* const kIceFragment = R"(#version 450 core
in vec3 v_pos;
in vec3 v_nrm;
in vec4 v_col;
uniform vec3 u_eye;
uniform vec3 u_sky;
uniform float u_fog;
uniform vec3 u_colour;
out vec4 o_col;
void main() {
  vec3 d = u_eye - v_pos;
  float q = 1.0 + dot(d, d) * u_fog;
  o_col = vec4(mix(u_sky, u_colour, 1.0 / (q * q)), 1.0);
}
)";

// the stencil pass (colour writes off)
const char* const kFlatFragment = R"(#version 450 core
in vec4 v_col;
out vec4 o_col;
void main() { o_col = v_col; }
)";

const char* const kOverlayVertex = R"(#version 450 core
layout(location = 0) in vec2 a_px;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_col;
layout(location = 3) in vec2 a_half;
uniform vec2 u_size;
out vec2 v_uv;
out vec2 v_half;
out vec4 v_col;
void main() {
  v_uv = a_uv;
  v_half = a_half;
  v_col = a_col;
  // y flipped like the scene: row 0 of the read-back image is the top
  gl_Position = vec4(a_px.x / u_size.x * 2.0 - 1.0, a_px.y / u_size.y * 2.0 - 1.0, 0.0, 1.0);
}
)";

// the overlay's glyphs; its panels, bars and lines (no texture: llvmpipe
// would sample the font on both sides of a branch, over the whole panels)
const char* const kOverlayFragment = R"(#version 450 core
in vec2 v_uv;
in vec4 v_col;
uniform sampler2D u_font;
out vec4 o_col;
void main() { o_col = vec4(v_col.rgb, v_col.a * texture(u_font, v_uv).r); }
)";

// (drawn after the resolve, one sample a pixel: the part of the pixel
// about its centre that the quad covers, along each side)
const char* const kOverlaySolidFragment = R"(#version 450 core
in vec2 v_uv;
in vec2 v_half;
in vec4 v_col;
out vec4 o_col;
void main() {
  vec2 c = clamp(v_half + 0.5 - abs(v_uv), 0.0, 1.0);
  o_col = vec4(v_col.rgb, v_col.a * c.x * c.y);
}
)";

#undef LEVELICE_GLSL_SURFACE_LIGHT
#undef LEVELICE_GLSL_WATER_AND_HAZE

}  // namespace levelice::render::detail
