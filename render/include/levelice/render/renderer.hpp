// The off-screen renderer: an OSMesa context (Mesa's llvmpipe, OpenGL 4.5
// core profile, no display and no GPU), drawing a RenderScene into an RGBA
// image (rows top to bottom).
//
// One frame:
//   ship (static mesh, body frame -> E by the pose), ice-edge walls and
//   broken pieces (rebuilt on the CPU each frame, relative to the scene
//   origin so that float precision holds far from E's origin) -> the intact
//   ice's top face: the ice outline is drawn as a triangle fan into the
//   stencil buffer (INVERT: inside = odd count, so the cusped, non-convex
//   outline needs no triangulation), then one large quad where the stencil
//   is set; the water where it is not (translucent, so the underwater hull
//   and the pressed-down pieces show) -> overlay (text, ice force plot).
// The projection flips y so that glReadPixels gives rows top first (no
// vflip in ffmpeg, none in the PNGs).
#pragma once

#include "levelice/engine/ship_model.hpp"
#include "levelice/render/image.hpp"
#include "levelice/render/scene.hpp"
#include "levelice/render/ship_mesh.hpp"

#include <memory>
#include <string>

namespace levelice::render {

struct RenderOptions {
  int width = 1280, height = 720;   ///< px (even, for H.264's yuv420p)
  int samples = 0;                  ///< multisample anti-aliasing (0: off; 4: smoother, slower)
  bool overlay = true;
  std::string font_path;            ///< empty: default_font_path()
  ShipLook look;                    ///< proportions of the lofted ship (deck heights, superstructure)
  /// Leave out pieces and walls wholly hidden behind the ship when the camera
  /// is fixed to it (bow, bow-top): the same picture, drawn faster (tested).
  bool cull_hidden = true;
};

class Renderer {
 public:
  /// Creates the OSMesa context and uploads the ship mesh.  Throws
  /// std::runtime_error if OSMesa, the shaders or the font fail.
  Renderer(const ShipModel& ship, RenderOptions opt = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `scene` and reads it back.  The image stays valid until the next draw.
  const Image& draw(const RenderScene& scene);

  const RenderOptions& options() const { return opt_; }
  /// GL_RENDERER and GL_VERSION, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)", "4.5 (Core Profile) Mesa 22.3.6".
  std::string gl_renderer() const;
  std::string gl_version() const;
  /// Triangles drawn in the last frame (3-D scene only).
  std::size_t last_triangles() const { return last_triangles_; }

 private:
  struct Impl;
  RenderOptions opt_;
  std::unique_ptr<Impl> impl_;
  Image image_;
  std::size_t last_triangles_ = 0;
};

}  // namespace levelice::render
