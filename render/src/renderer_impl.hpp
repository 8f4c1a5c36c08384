// The renderer's private parts (not installed): the GL helpers, the shader
// sources and the renderer's state, shared by renderer.cpp (set-up and the
// draw stages), overlay.cpp (the 2-D overlay), gl.cpp and shaders.cpp.
#pragma once

#include "levelice/render/renderer.hpp"

#include "levelice/render/ship_mesh.hpp"
#include "levelice/render/text.hpp"

#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace levelice::render {
namespace detail {

using M4 = Eigen::Matrix4f;
using V3f = Eigen::Vector3f;

/// Compiles one shader stage (std::runtime_error with the log on failure).
GLuint compile(GLenum type, const char* src);
/// Links a vertex and a fragment shader into a program.
GLuint link(const char* vs, const char* fs);
M4 look_at(const V3f& eye, const V3f& target, const V3f& up);
M4 perspective(float fovy, float aspect, float n, float f);
M4 orthographic(float half_w, float half_h, float n, float f);

/// A glyph's corner (u, v: font texture; hx < 0), or a plain quad's (u, v:
/// px from its middle along its sides; hx, hy: its half sides, px).
struct OverlayVertex {
  float x, y, u, v;
  float hx, hy;
  std::uint8_t c[4];
};

/// The lit shaders' vertex attributes (position, normal, colour) of a Vertex buffer.
void set_attribs_lit();
Vertex vtx(float x, float y, float z, float nx, float ny, float nz, const Rgba& c);

// the GLSL sources (shaders.cpp)
extern const char* const kLitVertex;
extern const char* const kVertexLitVertex;
extern const char* const kSolidVertex;
extern const char* const kSolidFragment;
extern const char* const kIceFragment;
extern const char* const kFlatFragment;
extern const char* const kOverlayVertex;
extern const char* const kOverlayFragment;
extern const char* const kOverlaySolidFragment;

/// The frame's view: the camera's matrices, relative to the scene's origin
/// (float precision stays at centimetres far from the origin of E).
struct FrameView {
  int x0 = 0, y0 = 0;     ///< the viewport's corner in the frame (rows from the top)
  int w = 0, h = 0;
  Vec2 o;                 ///< RenderScene::origin_E
  V3f eye, target, up, view_dir;
  M4 viewproj;
  bool orthographic = false;
  double far_m = 0;
};

/// Where each part of the dynamic vertex buffer starts and how long it is.
struct DynamicParts {
  GLint solid_count = 0;   ///< ice walls, pieces, solids (lit)
  GLint vlit_first = 0;    ///< the last of them from here: floating pieces' tops, lit per vertex
  GLint fan_count = 0;     ///< the channel's stencil triangles
  GLint top_first = 0;     ///< the intact ice's top quad (6 vertices)
  GLint thick_first = 0;   ///< varying ice: the shaded grid over the ice top (unlit)
  GLint thick_count = 0;
  GLint marks_first = 0;   ///< unlit marks drawn with the depth test (the waterline band seen from the side)
  GLint marks_count = 0;
  GLint over_first = 0;    ///< unlit marks drawn over everything, blended (contacts, flashes, track, top-view waterline)
  GLint over_count = 0;
};

/// The ship's depth as seen by a camera fixed to the ship (the bow and
/// bow-top cameras: the same picture of the ship in every frame), kept as
/// tiles of the farthest ship point, so that pieces and walls wholly behind
/// the ship are left out of the frame: they would fail the depth test in
/// every sample, so the picture is the same without them (tested), and they
/// cost llvmpipe as much as visible ones, with multisampling about 30 ms a
/// frame from the bow camera (occlusion.cpp).
struct OcclusionMap {
  static constexpr int kKey = 16;
  static constexpr int kTile = 8;    ///< px
  static constexpr int kDilate = 2;  ///< px: a tile counts the ship's depth this far around it (samples off the pixel centre)
  std::array<double, kKey> key{};    ///< the camera in the ship's body frame, its projection and the view's size
  int w = 0, h = 0, tiles_x = 0, tiles_y = 0;
  M4 view = M4::Identity(), viewproj = M4::Identity();   ///< body frame
  bool perspective = true;
  /// per tile: the largest distance along the view axis of the ship over the
  /// tile and kDilate px around it, or -1 where the ship does not cover all of it
  std::vector<float> tile_far;

  /// The camera of `s` in the ship's body frame (OcclusionMap::key).
  static std::array<double, kKey> key_of(const RenderScene& s, int w, int h);
  static bool same(const std::array<double, kKey>& a, const std::array<double, kKey>& b, double tol);
  /// True if every point of the box [lo, hi] (body frame) is hidden by the
  /// ship or outside the view.
  bool hides(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const;
};

/// Positions of E in the ship's body frame (float, for the occlusion tests).
struct BodyFrame {
  double x = 0, y = 0, c = 1, s = 0;   // the ship's position and cos, sin of its heading
  Eigen::Vector3f operator()(double ex, double ey, double ez) const {
    const double dx = ex - x, dy = ey - y;
    return Eigen::Vector3f(float(c * dx + s * dy), float(-s * dx + c * dy), float(ez));
  }
};

/// The line-load colour map, 0..1 -> dark blue, purple, red, orange, pale yellow.
Rgba load_colour(double f);

}  // namespace detail

struct Renderer::Impl {
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> osmesa_buffer;
  GLuint fbo = 0, colour_rb = 0, depth_rb = 0;
  GLuint resolve_fbo = 0, resolve_rb = 0;
  GLuint solid = 0, vlit = 0, ice = 0, flat = 0, overlay = 0, overlay_solid = 0;
  GLuint ship_vao = 0, ship_vbo = 0, dyn_vao = 0, dyn_vbo = 0, ov_vao = 0, ov_vbo = 0;
  GLuint font_tex = 0;
  GLsizei ship_vertices = 0;
  std::unique_ptr<FontAtlas> font;
  std::vector<Vertex> dyn;
  std::vector<detail::OverlayVertex> ov;
  std::size_t triangles = 0;   // of the frame's 3-D views
  // occlusion culling (occlusion.cpp): the maps made so far, the camera of
  // each view in the last frame, and the depth-only target the maps are drawn in
  std::vector<detail::OcclusionMap> occ_maps;
  std::array<std::array<double, detail::OcclusionMap::kKey>, 4> occ_last{};
  std::array<bool, 4> occ_have_last{};
  bool cull_hidden = true;   // RenderOptions::cull_hidden
  GLuint occ_fbo = 0, occ_rb = 0;
  int occ_w = 0, occ_h = 0;
  /// The map for the view of `s` if its camera has been fixed to the ship
  /// since the last frame (made the first time), else nullptr.
  const detail::OcclusionMap* occlusion_map(const RenderScene& s, int view_index, int w, int h);
  detail::OcclusionMap make_occlusion_map(const std::array<double, detail::OcclusionMap::kKey>& key, int w, int h);

  GLint uloc(GLuint prog, const char* name) const { return glGetUniformLocation(prog, name); }
  // the frames go to a framebuffer object: OSMesa's own buffer is a dummy
  void make_current() {
    if (!OSMesaMakeCurrent(ctx, osmesa_buffer.data(), GL_UNSIGNED_BYTE, 1, 1))
      throw std::runtime_error("render: OSMesaMakeCurrent failed");
  }
  void text(const std::string& s, float x, float y, const Rgba& c);
  void rect(float x0, float y0, float x1, float y1, const Rgba& c);
  void quad(float cx, float cy, float tx, float ty, float hx, float hy, const Rgba& c, bool soft_ends);
  void line(float x0, float y0, float x1, float y1, float width, const Rgba& c);
  void build_overlay(const RenderScene& s, int w, int h);
  void plot(const PlotSeries& p, float x0, float y0, float x1, float y1, double time, double span);
  void view_decorations(const RenderScene& v, int w, int h);
  float text_width(const std::string& s) const;
  void draw_view(const RenderScene& s, int view_index, int x0, int y0, int w, int h, const Eigen::Vector3f& sky,
                 bool cleared);
  // the draw stages after the geometry (renderer.cpp)
  void draw_scene(const RenderScene& s, const detail::FrameView& v, const detail::DynamicParts& parts,
                  const Eigen::Vector3f& sky);
  void draw_overlay(const RenderScene& s, int w, int h);
  void resolve(const RenderOptions& opt);
  void read_back(const RenderOptions& opt, Image& image);
};

}  // namespace levelice::render
