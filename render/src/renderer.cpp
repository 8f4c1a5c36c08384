// The OSMesa renderer; see the design note in renderer.hpp.  Set-up and the
// draw stages here; the GL helpers in gl.cpp, the GLSL in shaders.cpp, the
// 2-D overlay in overlay.cpp (their shared state: renderer_impl.hpp).
#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <stdexcept>

namespace levelice::render {

namespace {

using namespace detail;

const Rgba kIceTop{238, 243, 247, 255};
const Rgba kFloeTop{186, 207, 222, 255};    // broken ice: greyer and bluer than the sheet
const Rgba kFloeRim{62, 92, 112, 255};
const Rgba kFlash{255, 176, 40, 255};       // a piece just broken off
const Rgba kContact{0, 255, 240, 255};      // ice edge nodes in contact
const Rgba kTrack{255, 214, 0, 255};
const Rgba kCircle{255, 80, 200, 255};
const Rgba kIceWall{160, 204, 220, 255};
const float kWaterColour[3] = {0.13f, 0.27f, 0.35f};   // open water as seen from above, with some sky in it
// a far floe's top is the coarse one (PieceShape::coarse_top) when the
// outline differs from it by less than this many pixels
constexpr double kCoarsePx = 2.0;

}  // namespace

Rgba detail::load_colour(double f) {
  static const float stops[5][3] = {{40, 60, 110}, {130, 40, 170}, {225, 50, 50}, {255, 160, 30}, {255, 255, 160}};
  if (!(f > 0)) return Rgba{40, 60, 110, 255};
  const double x = std::min(f, 1.0) * 4.0;
  const int i = std::min(3, static_cast<int>(x));
  const float u = static_cast<float>(x - i);
  Rgba c{0, 0, 0, 255};
  for (int k = 0; k < 3; ++k) c[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(std::lround(stops[i][k] + u * (stops[i + 1][k] - stops[i][k])));
  return c;
}

Renderer::Renderer(const ShipModel& ship, RenderOptions opt) : opt_(std::move(opt)), impl_(std::make_unique<Impl>()) {
  if (opt_.width < 16 || opt_.height < 16) throw std::runtime_error("render: image size below 16 px");
  Impl& I = *impl_;
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 4, OSMESA_CONTEXT_MINOR_VERSION, 5, 0};
  I.ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!I.ctx) throw std::runtime_error("render: OSMesa could not create an OpenGL 4.5 core context (libosmesa6, llvmpipe)");
  I.osmesa_buffer.assign(16, 0);
  I.make_current();

  // the render target: a framebuffer object with depth and stencil
  const GLsizei w = opt_.width, h = opt_.height;
  glGenFramebuffers(1, &I.fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, I.fbo);
  glGenRenderbuffers(1, &I.colour_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, I.colour_rb);
  if (opt_.samples > 0) glRenderbufferStorageMultisample(GL_RENDERBUFFER, opt_.samples, GL_RGBA8, w, h);
  else glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, I.colour_rb);
  glGenRenderbuffers(1, &I.depth_rb);
  glBindRenderbuffer(GL_RENDERBUFFER, I.depth_rb);
  if (opt_.samples > 0) glRenderbufferStorageMultisample(GL_RENDERBUFFER, opt_.samples, GL_DEPTH24_STENCIL8, w, h);
  else glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH24_STENCIL8, w, h);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, I.depth_rb);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
    throw std::runtime_error("render: framebuffer incomplete (samples = " + std::to_string(opt_.samples) + ")");
  if (opt_.samples > 0) {
    glGenFramebuffers(1, &I.resolve_fbo);
    glBindFramebuffer(GL_FRAMEBUFFER, I.resolve_fbo);
    glGenRenderbuffers(1, &I.resolve_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, I.resolve_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, I.resolve_rb);
  }

  I.solid = link(kSolidVertex, kSolidFragment);
  I.vlit = link(kVertexLitVertex, kFlatFragment);
  I.ice = link(kLitVertex, kIceFragment);
  I.flat = link(kLitVertex, kFlatFragment);
  I.overlay = link(kOverlayVertex, kOverlayFragment);
  I.overlay_solid = link(kOverlayVertex, kOverlaySolidFragment);

  // the ship: static, in the body frame
  const Mesh mesh = make_ship_mesh(ship, opt_.look);
  I.ship_vertices = static_cast<GLsizei>(mesh.vertices.size());
  glGenVertexArrays(1, &I.ship_vao);
  glBindVertexArray(I.ship_vao);
  glGenBuffers(1, &I.ship_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, I.ship_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(Vertex)), mesh.vertices.data(),
               GL_STATIC_DRAW);
  set_attribs_lit();
  glGenVertexArrays(1, &I.dyn_vao);
  glBindVertexArray(I.dyn_vao);
  glGenBuffers(1, &I.dyn_vbo);
  glBindBuffer(GL_ARRAY_BUFFER, I.dyn_vbo);
  set_attribs_lit();

  // overlay
  if (opt_.overlay) {
    const int px = std::max(9, static_cast<int>(std::lround(0.028 * opt_.height)));
    I.font = std::make_unique<FontAtlas>(opt_.font_path.empty() ? default_font_path() : opt_.font_path, px);
    glGenTextures(1, &I.font_tex);
    glBindTexture(GL_TEXTURE_2D, I.font_tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_R8, I.font->width(), I.font->height(), 0, GL_RED, GL_UNSIGNED_BYTE,
                 I.font->pixels().data());
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glGenVertexArrays(1, &I.ov_vao);
    glBindVertexArray(I.ov_vao);
    glGenBuffers(1, &I.ov_vbo);
    glBindBuffer(GL_ARRAY_BUFFER, I.ov_vbo);
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), reinterpret_cast<void*>(offsetof(OverlayVertex, x)));
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), reinterpret_cast<void*>(offsetof(OverlayVertex, u)));
    glEnableVertexAttribArray(2);
    glVertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(OverlayVertex), reinterpret_cast<void*>(offsetof(OverlayVertex, c)));
    glEnableVertexAttribArray(3);
    glVertexAttribPointer(3, 2, GL_FLOAT, GL_FALSE, sizeof(OverlayVertex), reinterpret_cast<void*>(offsetof(OverlayVertex, hx)));
  }
  glBindVertexArray(0);
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("render: OpenGL error " + std::to_string(e) + " while setting up");
  image_ = Image(opt_.width, opt_.height);
}

Renderer::~Renderer() {
  if (impl_ && impl_->ctx) {
    Impl& I = *impl_;
    I.make_current();
    glDeleteBuffers(1, &I.ship_vbo);
    glDeleteBuffers(1, &I.dyn_vbo);
    glDeleteVertexArrays(1, &I.ship_vao);
    glDeleteVertexArrays(1, &I.dyn_vao);
    if (I.ov_vbo) glDeleteBuffers(1, &I.ov_vbo);
    if (I.ov_vao) glDeleteVertexArrays(1, &I.ov_vao);
    if (I.font_tex) glDeleteTextures(1, &I.font_tex);
    for (GLuint p : {I.solid, I.vlit, I.ice, I.flat}) glDeleteProgram(p);
    glDeleteProgram(I.overlay);
    glDeleteProgram(I.overlay_solid);
    if (I.occ_rb) glDeleteRenderbuffers(1, &I.occ_rb);
    if (I.occ_fbo) glDeleteFramebuffers(1, &I.occ_fbo);
    glDeleteRenderbuffers(1, &I.colour_rb);
    glDeleteRenderbuffers(1, &I.depth_rb);
    glDeleteFramebuffers(1, &I.fbo);
    if (I.resolve_fbo) {
      glDeleteRenderbuffers(1, &I.resolve_rb);
      glDeleteFramebuffers(1, &I.resolve_fbo);
    }
    OSMesaDestroyContext(I.ctx);
  }
}

std::string Renderer::gl_renderer() const {
  impl_->make_current();
  const GLubyte* s = glGetString(GL_RENDERER);
  return s ? reinterpret_cast<const char*>(s) : "";
}

std::string Renderer::gl_version() const {
  impl_->make_current();
  const GLubyte* s = glGetString(GL_VERSION);
  return s ? reinterpret_cast<const char*>(s) : "";
}

namespace {

FrameView frame_view(const RenderScene& s, int w, int h) {
  FrameView v;
  v.w = w;
  v.h = h;
  v.o = s.origin_E;
  const float aspect = static_cast<float>(w) / static_cast<float>(h);
  auto rel = [&](const Eigen::Vector3d& p) { return V3f(float(p.x() - v.o.x()), float(p.y() - v.o.y()), float(p.z())); };
  const Camera& cam = s.camera;
  v.eye = rel(cam.eye);
  v.target = rel(cam.target);
  v.up = cam.up.cast<float>();
  M4 proj = cam.orthographic
                ? orthographic(float(cam.ortho_height) * aspect / 2, float(cam.ortho_height) / 2, float(cam.near_m), float(cam.far_m))
                : perspective(float(cam.fov_y), aspect, float(cam.near_m), float(cam.far_m));
  M4 flip = M4::Identity();
  flip(1, 1) = -1;   // rows top first in the read-back image
  v.viewproj = flip * proj * look_at(v.eye, v.target, v.up);
  v.view_dir = (v.target - v.eye).normalized();
  v.orthographic = cam.orthographic;
  v.far_m = cam.far_m;
  return v;
}

/// The dynamic geometry, in this order: the ice walls near the focus, the
/// visible pieces, the extra solids | the channel's stencil fan | the intact
/// ice's top quad.
/// `occ` (may be null): pieces and runs of wall hidden behind the ship are left out.
DynamicParts build_dynamic_geometry(const RenderScene& s, std::vector<Vertex>& d, const OcclusionMap* occ) {
  const Camera& cam = s.camera;
  const Vec2 o = s.origin_E;
  d.clear();
  const BodyFrame body{s.ship.x, s.ship.y, std::cos(s.ship.psi), std::sin(s.ship.psi)};
  // a triangle (counter-clockwise from outside, as the meshes are) seen from
  // behind, by more than 0.06 deg from edge-on: back-face culling drops it
  const V3f eye_rel(float(cam.eye.x() - o.x()), float(cam.eye.y() - o.y()), float(cam.eye.z()));
  const V3f look_dir = V3f(float(cam.target.x() - cam.eye.x()), float(cam.target.y() - cam.eye.y()),
                           float(cam.target.z() - cam.eye.z())).normalized();
  const auto back_facing = [&](const Vertex& a, const Vertex& b, const Vertex& c) {
    const V3f pa(a.p[0], a.p[1], a.p[2]), pb(b.p[0], b.p[1], b.p[2]), pc(c.p[0], c.p[1], c.p[2]);
    const V3f n = (pb - pa).cross(pc - pa);
    const float nn = n.norm();
    if (!(nn > 0.0f)) return false;
    const V3f to_eye = cam.orthographic ? V3f(-look_dir) : V3f((eye_rel - pa).normalized());
    return n.dot(to_eye) < -1e-3f * nn;
  };
  const float top = float(s.ice_top_z), bottom = float(s.ice_bottom_z);
  if (s.has_ice) {
    const double r2 = s.view_radius * s.view_radius;
    constexpr std::size_t kRun = 8;   // walls are tested for occlusion in runs of this many segments
    bool run_hidden = false;
    for (std::size_t i = 0; !cam.orthographic && i + 1 < s.edge.size(); ++i) {   // from straight above walls have no area
      if (occ && i % kRun == 0) {
        Eigen::Vector3f lo = body(s.edge[i].x(), s.edge[i].y(), bottom), hi = lo;
        for (std::size_t k = i; k <= std::min(i + kRun, s.edge.size() - 1); ++k)
          for (const float z : {bottom, top}) {
            const Eigen::Vector3f q = body(s.edge[k].x(), s.edge[k].y(), z);
            lo = lo.cwiseMin(q);
            hi = hi.cwiseMax(q);
          }
        run_hidden = occ->hides(lo, hi);
      }
      if (run_hidden) continue;
      const Vec2& a = s.edge[i];
      const Vec2& b = s.edge[i + 1];
      if ((a - s.focus_E).squaredNorm() > r2 && (b - s.focus_E).squaredNorm() > r2) continue;
      if ((a - Vec2(cam.eye.x(), cam.eye.y())).squaredNorm() > 400.0 * 400.0) continue;   // a line at most, far off
      const Vec2 t = b - a;
      const double len = t.norm();
      if (len < 1e-6) continue;
      const float nx = float(t.y() / len), ny = float(-t.x() / len);
      const float ax = float(a.x() - o.x()), ay = float(a.y() - o.y()), bx = float(b.x() - o.x()), by = float(b.y() - o.y());
      const Vertex v0 = vtx(ax, ay, bottom, nx, ny, 0, kIceWall), v1 = vtx(bx, by, bottom, nx, ny, 0, kIceWall),
                   v2 = vtx(bx, by, top, nx, ny, 0, kIceWall), v3 = vtx(ax, ay, top, nx, ny, 0, kIceWall);
      d.insert(d.end(), {v0, v1, v2, v0, v2, v3});
    }
  }
  std::vector<Vertex> tops;
  if (s.debris) {
    const auto& pieces = s.debris->pieces();
    const auto& shapes = s.debris->shapes();
    const Vec2 eye_xy(cam.eye.x(), cam.eye.y());
    const double view_h = s.viewport.h > 0 ? double(s.viewport.h) : 720.0;
    const double px_per_rad = view_h / (2.0 * std::tan(0.5 * cam.fov_y));
    for (std::uint32_t idx : s.visible_pieces) {
      const Piece& p = pieces[idx];
      const PieceShape& shape = shapes[p.shape];
      // a piece lying flat shows no bottom; from straight above, or far off,
      // no sides either
      const bool flat = !p.in_contact && p.tilt.w() > 0.99995;
      std::size_t count = shape.mesh.vertices.size();
      if (occ) {
        // the sphere about the centre that holds the piece (and its rim, 1.2 cm up)
        float r2max = 0.0f;
        for (const Vertex& v : shape.mesh.vertices) r2max = std::max(r2max, v.p[0] * v.p[0] + v.p[1] * v.p[1] + v.p[2] * v.p[2]);
        const float r = std::sqrt(r2max) + 0.02f;
        const Eigen::Vector3f c = body(p.centre_E.x(), p.centre_E.y(), p.z);
        if (occ->hides(c - Eigen::Vector3f::Constant(r), c + Eigen::Vector3f::Constant(r))) continue;
      }
      if (flat) {
        const bool top_only = cam.orthographic || (p.centre_E - eye_xy).squaredNorm() > 150.0 * 150.0;
        count = top_only ? shape.top_vertices : shape.mesh.vertices.size() - shape.bottom_vertices;
      }
      const Eigen::Matrix3f R = p.rotation().cast<float>();
      const V3f t(float(p.centre_E.x() - o.x()), float(p.centre_E.y() - o.y()), float(p.z));
      // (both buffers hold whole triangles between pieces)
      const auto emit_to = [&](std::vector<Vertex>& out, const Vertex& v) {
        const V3f q = R * V3f(v.p[0], v.p[1], v.p[2]) + t;
        const V3f n = R * V3f(v.n[0], v.n[1], v.n[2]);
        out.push_back(Vertex{{q.x(), q.y(), q.z()}, {n.x(), n.y(), n.z()}, {v.c[0], v.c[1], v.c[2], v.c[3]}});
        if (out.size() % 3 == 0 && back_facing(out[out.size() - 3], out[out.size() - 2], out[out.size() - 1]))
          out.resize(out.size() - 3);   // GL would cull it (the margin leaves the nearly edge-on to GL)
      };
      const auto emit = [&](const Vertex& v) { emit_to(d, v); };
      // a floating piece's top is lit per vertex (drawn after the rest)
      std::vector<Vertex>& top_out = flat ? tops : d;
      const auto emit_top = [&](const Vertex& v) { emit_to(top_out, v); };
      // layout: top, sides, bottom (PieceShape).  The top twice: in the
      // outline colour at full size, then tinted, drawn in a little from the
      // edge and a centimetre higher, so each floe has a dark rim; a new
      // piece shows the break colour, fading into the floe tint.
      const double age = s.piece_flash_s > 0 ? (s.time - p.born) / s.piece_flash_s : 1.0;
      const float fl = age >= 0 && age < 1 ? float(1 - age) : 0.0f;
      const Rgba tint{static_cast<std::uint8_t>(kFloeTop[0] + fl * (kFlash[0] - kFloeTop[0])),
                      static_cast<std::uint8_t>(kFloeTop[1] + fl * (kFlash[1] - kFloeTop[1])),
                      static_cast<std::uint8_t>(kFloeTop[2] + fl * (kFlash[2] - kFloeTop[2])), 255};
      const float inset = float(std::max(0.55, 1.0 - (cam.orthographic ? 0.35 : 0.22) / std::max(shape.radius, 0.3)));
      // a rim under a pixel wide (far off): one top in the mean of the rim
      // and the tint over the top's area, which is what the pixel shows of
      // the two (half the triangles of the far floes, which llvmpipe's
      // multisampled rasterizer pays for whatever their size)
      // (perspective views only: from above the floes are all about as far,
      // and the rims of a small frame's top view, about a pixel, show)
      const double rim_m = (1.0 - inset) * shape.radius;
      if (!cam.orthographic && rim_m * px_per_rad < std::max(1e-3, double((t - eye_rel).norm()))) {
        const float a = inset * inset;   // the tint's share of the top
        const Rgba mean{static_cast<std::uint8_t>(std::lround(kFloeRim[0] + a * (tint[0] - kFloeRim[0]))),
                        static_cast<std::uint8_t>(std::lround(kFloeRim[1] + a * (tint[1] - kFloeRim[1]))),
                        static_cast<std::uint8_t>(std::lround(kFloeRim[2] + a * (tint[2] - kFloeRim[2]))), 255};
        // farther still, where the outline cut to four vertices is within
        // kCoarsePx of the full one on the screen (at most: the view's
        // foreshortening shrinks it further), that top: two triangles, which
        // llvmpipe pays for by the 4x4 blocks they cross, not by their area
        const double dist = std::max(1e-3, double((t - eye_rel).norm()));
        const bool coarse = count == shape.top_vertices && !shape.coarse_top.vertices.empty() &&
                            shape.coarse_error * px_per_rad < kCoarsePx * dist;
        const std::vector<Vertex>& top_mesh = coarse ? shape.coarse_top.vertices : shape.mesh.vertices;
        const std::size_t top_n = coarse ? top_mesh.size() : shape.top_vertices;
        for (std::size_t k = 0; k < top_n; ++k) {
          Vertex v = top_mesh[k];
          std::copy(mean.begin(), mean.end(), v.c);
          emit_top(v);
        }
        for (std::size_t k = shape.top_vertices; k < count; ++k) emit(shape.mesh.vertices[k]);
        continue;
      }
      for (std::size_t k = 0; k < shape.top_vertices; ++k) {
        Vertex v = shape.mesh.vertices[k];
        std::copy(kFloeRim.begin(), kFloeRim.end(), v.c);
        emit_top(v);
      }
      for (std::size_t k = 0; k < shape.top_vertices; ++k) {
        Vertex v = shape.mesh.vertices[k];
        v.p[0] *= inset;
        v.p[1] *= inset;
        v.p[2] += 0.012f;
        std::copy(tint.begin(), tint.end(), v.c);
        emit_top(v);
      }
      for (std::size_t k = shape.top_vertices; k < count; ++k) emit(shape.mesh.vertices[k]);
    }
  }
  for (const Solid& b : s.solids) {
    if (!b.mesh) continue;
    const Eigen::Matrix3f R = b.pose_E.linear().cast<float>();
    const V3f t(float(b.pose_E.translation().x() - o.x()), float(b.pose_E.translation().y() - o.y()),
                float(b.pose_E.translation().z()));
    for (const Vertex& v : b.mesh->vertices) {
      const V3f q = R * V3f(v.p[0], v.p[1], v.p[2]) + t;
      const V3f n = R * V3f(v.n[0], v.n[1], v.n[2]);
      d.push_back(Vertex{{q.x(), q.y(), q.z()}, {n.x(), n.y(), n.z()}, {v.c[0], v.c[1], v.c[2], v.c[3]}});
    }
  }
  const GLint vlit_first = static_cast<GLint>(d.size());
  d.insert(d.end(), tops.begin(), tops.end());
  const GLint solid_count = static_cast<GLint>(d.size());
  if (s.has_ice && s.channel.size() >= 3 && !s.track.empty()) {
    // The channel's stencil triangles (pivot, c_i, c_i+1): any pivot gives
    // the right parity, and so does a pivot that moves, as long as it moves
    // along a fixed polyline and comes back to where it started (each
    // pivot change P -> P' adds the triangle (P, P', c), and a closed walk
    // on a polyline encloses nothing).  The pivot is the track point nearest
    // to each channel point, walked to step by step, so that the triangles
    // stay small.
    const std::vector<Vec2>& tr = s.track;
    const std::vector<Vec2>& ch = s.channel;
    auto rel2 = [&](const Vec2& p) { return Vec2(p - o); };
    auto tri = [&](const Vec2& a, const Vec2& b, const Vec2& c) {
      if (occ) {
        // hidden behind the ship, so is the ice top there: its parity does not matter
        const Eigen::Vector3f qa = body(a.x(), a.y(), top), qb = body(b.x(), b.y(), top), qc = body(c.x(), c.y(), top);
        if (occ->hides(qa.cwiseMin(qb).cwiseMin(qc), qa.cwiseMax(qb).cwiseMax(qc))) return;
      }
      const Vec2 ra = rel2(a), rb = rel2(b), rc = rel2(c);
      d.push_back(vtx(float(ra.x()), float(ra.y()), top, 0, 0, 1, kIceTop));
      d.push_back(vtx(float(rb.x()), float(rb.y()), top, 0, 0, 1, kIceTop));
      d.push_back(vtx(float(rc.x()), float(rc.y()), top, 0, 0, 1, kIceTop));
    };
    auto nearest = [&](const Vec2& p, std::size_t from) {
      // walk downhill from the last pivot; look everywhere if that ends far off
      std::size_t j = from;
      while (j + 1 < tr.size() && (tr[j + 1] - p).squaredNorm() < (tr[j] - p).squaredNorm()) ++j;
      while (j > 0 && (tr[j - 1] - p).squaredNorm() < (tr[j] - p).squaredNorm()) --j;
      if ((tr[j] - p).squaredNorm() > 40.0 * 40.0)
        for (std::size_t k = 0; k < tr.size(); ++k)
          if ((tr[k] - p).squaredNorm() < (tr[j] - p).squaredNorm()) j = k;
      return j;
    };
    auto walk = [&](std::size_t& j, std::size_t to, const Vec2& c) {
      while (j != to) {
        const std::size_t next = to > j ? j + 1 : j - 1;
        tri(tr[j], tr[next], c);
        j = next;
      }
    };
    const std::size_t n = ch.size();
    const std::size_t j0 = nearest(ch[0], 0);
    std::size_t j = j0;
    for (std::size_t i = 0; i < n; ++i) {
      const Vec2& a = ch[i];
      const Vec2& b = ch[(i + 1) % n];
      tri(tr[j], a, b);
      walk(j, i + 1 < n ? nearest(b, j) : j0, b);
    }
  }
  const GLint fan_count = static_cast<GLint>(d.size()) - solid_count;
  if (s.has_ice) {
    // the half-plane of intact ice ahead of the initial edge, to the horizon
    const double far = 30000.0;
    const Vec2 p0 = s.sheet_point_E - far * s.sheet_along - o, p1 = s.sheet_point_E + far * s.sheet_along - o;
    const Vec2 p2 = p1 + far * s.sheet_into, p3 = p0 + far * s.sheet_into;
    const Vertex a = vtx(float(p0.x()), float(p0.y()), top, 0, 0, 1, kIceTop),
                 b = vtx(float(p1.x()), float(p1.y()), top, 0, 0, 1, kIceTop),
                 c = vtx(float(p2.x()), float(p2.y()), top, 0, 0, 1, kIceTop),
                 e = vtx(float(p3.x()), float(p3.y()), top, 0, 0, 1, kIceTop);
    d.insert(d.end(), {a, b, c, a, c, e});
  }
  DynamicParts parts;
  parts.solid_count = solid_count;
  parts.vlit_first = vlit_first;
  parts.fan_count = fan_count;
  parts.top_first = solid_count + fan_count;
  const std::size_t n_top = s.has_ice ? 6 : 0;
  parts.thick_first = parts.top_first + static_cast<GLint>(n_top);
  if (s.has_ice && s.thickness_n >= 2) {
    // thicker ice greyer and bluer, thinner whiter (factor 0.5 .. 1.5 of the mean)
    const int n = s.thickness_n;
    const float z_top = float(s.ice_top_z);
    auto colour = [&](float f) {
      const float t = std::clamp((f - 0.5f) / 1.0f, 0.0f, 1.0f);
      const float thin[3] = {236, 241, 246}, thick[3] = {150, 172, 196};
      return Rgba{static_cast<std::uint8_t>(thin[0] + t * (thick[0] - thin[0])),
                  static_cast<std::uint8_t>(thin[1] + t * (thick[1] - thin[1])),
                  static_cast<std::uint8_t>(thin[2] + t * (thick[2] - thin[2])), 255};
    };
    auto corner = [&](int x, int y) {
      const Vec2 p = s.thickness_origin_E + s.thickness_cell_m * Vec2(double(x), double(y)) - o;
      return vtx(float(p.x()), float(p.y()), z_top, 0, 0, 1, colour(s.thickness_factor[static_cast<std::size_t>(y * n + x)]));
    };
    for (int y = 0; y + 1 < n; ++y)
      for (int x = 0; x + 1 < n; ++x) {
        const Vertex a = corner(x, y), b = corner(x + 1, y), c = corner(x + 1, y + 1), e = corner(x, y + 1);
        d.insert(d.end(), {a, b, c, a, c, e});
      }
  }
  parts.thick_count = static_cast<GLint>(d.size()) - parts.thick_first;
  parts.marks_first = static_cast<GLint>(d.size());
  auto quad = [&](const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& e, float z, const Rgba& col) {
    const Vec2 ra = a - o, rb = b - o, rc = c - o, re = e - o;
    const Vertex va = vtx(float(ra.x()), float(ra.y()), z, 0, 0, 1, col), vb = vtx(float(rb.x()), float(rb.y()), z, 0, 0, 1, col),
                 vc = vtx(float(rc.x()), float(rc.y()), z, 0, 0, 1, col), ve = vtx(float(re.x()), float(re.y()), z, 0, 0, 1, col);
    d.insert(d.end(), {va, vb, vc, va, vc, ve});
  };
  auto band = [&](const Vec2& a, const Vec2& b, double width, float z, const Rgba& col) {
    const Vec2 t = b - a;
    const double len = t.norm();
    if (len < 1e-9) return;
    const Vec2 n = Vec2(-t.y(), t.x()) * (0.5 * width / len);
    quad(a - n, b - n, b + n, a + n, z, col);
  };
  // the waterline coloured by its load: outward normal of each segment
  const std::vector<Vec2>& wl = s.waterline_E;
  double area2 = 0;
  for (std::size_t i = 0; i + 1 < wl.size(); ++i) area2 += cross(wl[i], wl[i + 1]);
  const double out_sign = area2 >= 0 ? 1.0 : -1.0;   // counter-clockwise: outward is to the right
  const float z_band = float(std::max(s.ice_top_z, 0.0)) + 0.03f;
  if (!s.waterline_over_deck) {
    for (std::size_t i = 0; i + 1 < wl.size(); ++i) {
      const Vec2 t = wl[i + 1] - wl[i];
      const double len = t.norm();
      if (len < 1e-9) continue;
      const Vec2 n = out_sign * Vec2(t.y(), -t.x()) / len;
      const Rgba col = load_colour(i < s.line_load.size() ? s.line_load[i] / s.line_load_max : 0.0);
      const Vec2 a0 = wl[i] + 0.10 * n - o, b0 = wl[i + 1] + 0.10 * n - o, a1 = wl[i] + 0.55 * n - o, b1 = wl[i + 1] + 0.55 * n - o;
      const Vertex v0 = vtx(float(a0.x()), float(a0.y()), -0.05f, float(n.x()), float(n.y()), 0, col),
                   v1 = vtx(float(b0.x()), float(b0.y()), -0.05f, float(n.x()), float(n.y()), 0, col),
                   v2 = vtx(float(b1.x()), float(b1.y()), 1.0f, float(n.x()), float(n.y()), 0, col),
                   v3 = vtx(float(a1.x()), float(a1.y()), 1.0f, float(n.x()), float(n.y()), 0, col);
      d.insert(d.end(), {v0, v1, v2, v0, v2, v3});
    }
  }
  // one pixel in metres (about), for marks that must stay visible
  const double px_m = cam.orthographic ? cam.ortho_height / 720.0 : 0.05;
  // the breaks: a ring that widens and fades where the wedge left (seen
  // from the side behind the hull where the hull hides it; from above over it)
  auto flashes = [&] {
    for (const BreakFlash& f : s.flashes) {
      const double r = f.radius * (0.5 + 0.7 * f.age);
      const Rgba col{kFlash[0], kFlash[1], kFlash[2], static_cast<std::uint8_t>(255 * (1 - f.age))};
      const int segs = 16;
      for (int k = 0; k < segs; ++k) {
        const double a0 = 2 * 3.14159265358979 * k / segs, a1 = 2 * 3.14159265358979 * (k + 1) / segs;
        band(f.centre_E + r * Vec2(std::cos(a0), std::sin(a0)), f.centre_E + r * Vec2(std::cos(a1), std::sin(a1)),
             std::max(0.25, 2.0 * px_m), z_band + 0.02f, col);
      }
    }
  };
  if (!cam.orthographic) flashes();
  parts.marks_count = static_cast<GLint>(d.size()) - parts.marks_first;
  parts.over_first = static_cast<GLint>(d.size());
  if (s.waterline_over_deck) {
    const double wband = std::max(0.35, 3.0 * px_m);
    for (std::size_t i = 0; i + 1 < wl.size(); ++i) {
      const Rgba col = load_colour(i < s.line_load.size() ? s.line_load[i] / s.line_load_max : 0.0);
      band(wl[i], wl[i + 1], wband, 30.0f, col);
    }
  }
  if (!s.track_line.empty()) {
    for (std::size_t i = 0; i + 1 < s.track_line.size(); ++i)
      band(s.track_line[i], s.track_line[i + 1], s.line_width_m, 30.5f, kTrack);
  }
  if (s.circle_ok) {
    const int segs = 180;
    for (int k = 0; k < segs; k += 2) {   // dashed
      const double a0 = 2 * 3.14159265358979 * k / segs, a1 = 2 * 3.14159265358979 * (k + 1) / segs;
      band(s.circle_centre_E + s.circle_radius * Vec2(std::cos(a0), std::sin(a0)),
           s.circle_centre_E + s.circle_radius * Vec2(std::cos(a1), std::sin(a1)), s.line_width_m, 30.6f, kCircle);
    }
    const Vec2 c = s.circle_centre_E;
    const double r = 6 * s.line_width_m;
    band(c - Vec2(r, 0), c + Vec2(r, 0), s.line_width_m, 30.6f, kCircle);
    band(c - Vec2(0, r), c + Vec2(0, r), s.line_width_m, 30.6f, kCircle);
  }
  if (cam.orthographic) flashes();
  // the ice edge nodes in contact
  const double node = std::max(0.3, 4.0 * px_m);
  for (const Vec2& p : s.contact_nodes_E)
    quad(p + Vec2(-node / 2, -node / 2), p + Vec2(node / 2, -node / 2), p + Vec2(node / 2, node / 2),
         p + Vec2(-node / 2, node / 2), z_band + 0.04f, kContact);
  parts.over_count = static_cast<GLint>(d.size()) - parts.over_first;
  return parts;
}

/// The background: the water, and the sky above the far edge of the ground.
/// `cleared`: the whole frame has just been cleared to the water colour
/// (split layout), so only the sky is left to clear.
void clear_background(const FrameView& v, const Eigen::Vector3f& sky, bool cleared) {
  const int w = v.w, h = v.h;
  const V3f& eye = v.eye;
  const M4& viewproj = v.viewproj;
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(kWaterColour[0], kWaterColour[1], kWaterColour[2], 1.0f);
  glClearStencil(0);
  glEnable(GL_SCISSOR_TEST);
  glScissor(v.x0, v.y0, w, h);
  if (!cleared) glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  if (!v.orthographic) {
    const V3f f = v.view_dir;
    const Eigen::Vector2f hz = Eigen::Vector2f(f.x(), f.y()).normalized();
    const float hf = hz.x() * f.x() + hz.y() * f.y();
    const float t = (0.995f * float(v.far_m) + eye.z() * f.z()) / std::max(hf, 1e-3f);
    auto row = [&](const V3f& p) {
      const Eigen::Vector4f c = viewproj * Eigen::Vector4f(p.x(), p.y(), p.z(), 1.0f);
      return (c.y() / c.w() + 1.0f) * 0.5f * float(h);
    };
    const float r_far = row(V3f(eye.x() + t * hz.x(), eye.y() + t * hz.y(), 0.0f));
    const float r_up = row(V3f(eye.x() + t * hz.x(), eye.y() + t * hz.y(), 0.5f * t));
    const int split = std::clamp(static_cast<int>(std::lround(r_far)), 0, h);
    if (r_up < r_far) glScissor(v.x0, v.y0, w, split);
    else glScissor(v.x0, v.y0 + split, w, h - split);
    glClearColor(sky.x(), sky.y(), sky.z(), 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
  }
  glScissor(v.x0, v.y0, w, h);
}

/// The split layout's background: the whole frame is cleared to the water
/// colour, with depth and stencil, and the frame's cells (cut at the panels'
/// edges) that no panel covers are then cleared dark.  llvmpipe clears a
/// whole surface in its tiles, in a pass like a memset, but a scissored clear
/// by drawing a quad, which with multisampling costs every sample (the
/// panels' own scissored clears were 8.6 % of the split layout's
/// instructions, callgrind, transit at 60 s; the same pixels).
void clear_outside(const std::vector<RenderScene>& panels, int w, int h) {
  glDisable(GL_SCISSOR_TEST);
  glDepthMask(GL_TRUE);
  glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
  glClearColor(kWaterColour[0], kWaterColour[1], kWaterColour[2], 1.0f);
  glClearStencil(0);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);
  std::vector<int> xs = {0, w}, ys = {0, h};
  for (const RenderScene& p : panels) {
    const PixelRect r = p.viewport;
    if (r.w <= 0 || r.h <= 0) continue;
    xs.insert(xs.end(), {std::clamp(r.x, 0, w), std::clamp(r.x + r.w, 0, w)});
    ys.insert(ys.end(), {std::clamp(r.y, 0, h), std::clamp(r.y + r.h, 0, h)});
  }
  std::sort(xs.begin(), xs.end());
  xs.erase(std::unique(xs.begin(), xs.end()), xs.end());
  std::sort(ys.begin(), ys.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  glEnable(GL_SCISSOR_TEST);
  glClearColor(0.03f, 0.07f, 0.11f, 1.0f);
  for (std::size_t j = 0; j + 1 < ys.size(); ++j)
    for (std::size_t i = 0; i + 1 < xs.size(); ++i) {
      bool covered = false;
      for (const RenderScene& p : panels) {
        const PixelRect r = p.viewport;
        if (r.w > 0 && r.h > 0 && xs[i] >= r.x && xs[i + 1] <= r.x + r.w && ys[j] >= r.y && ys[j + 1] <= r.y + r.h) covered = true;
      }
      if (covered) continue;
      // rows from the top in the image are framebuffer rows (the projections flip y)
      glScissor(xs[i], ys[j], xs[i + 1] - xs[i], ys[j + 1] - ys[j]);
      glClear(GL_COLOR_BUFFER_BIT);
    }
  glDisable(GL_SCISSOR_TEST);
}

/// The 3-D scene: the ship, the walls and pieces, the channel into the
/// stencil, the intact ice's top outside it.
}  // namespace

void Renderer::Impl::draw_scene(const RenderScene& s, const FrameView& v, const DynamicParts& parts,
                                const Eigen::Vector3f& sky) {
  Impl& I = *this;
  const Vec2 o = v.o;
  const V3f& eye = v.eye;
  const V3f& view_dir = v.view_dir;
  const M4& viewproj = v.viewproj;
  const std::vector<Vertex>& d = I.dyn;
  const GLint solid_count = parts.solid_count, fan_count = parts.fan_count, top_first = parts.top_first;
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_BLEND);
  glDisable(GL_STENCIL_TEST);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CW);   // the y flip reverses the winding

  const V3f sun = V3f(0.30f, -0.55f, 0.78f).normalized();
  const float persp = v.orthographic ? 0.0f : 1.0f;
  // haze 1 / (1 + (d / D)^2)^2 (no sqrt, no exp per pixel): 0.99 at 100 m,
  // 0.35 at D = 1200 m, 0.02 at the far plane (3000 m)
  const float fog = v.orthographic ? 0.0f : 1.0f / (1200.0f * 1200.0f);
  const M4 identity = M4::Identity();
  auto use = [&](GLuint prog, const M4& model) {
    glUseProgram(prog);
    glUniformMatrix4fv(I.uloc(prog, "u_viewproj"), 1, GL_FALSE, viewproj.data());
    glUniformMatrix4fv(I.uloc(prog, "u_model"), 1, GL_FALSE, model.data());
    glUniform3f(I.uloc(prog, "u_eye"), eye.x(), eye.y(), eye.z());
    glUniform3f(I.uloc(prog, "u_view_dir"), view_dir.x(), view_dir.y(), view_dir.z());
    glUniform1f(I.uloc(prog, "u_persp"), persp);
    glUniform3f(I.uloc(prog, "u_sun"), sun.x(), sun.y(), sun.z());
    glUniform3f(I.uloc(prog, "u_sky"), sky.x(), sky.y(), sky.z());
    glUniform1f(I.uloc(prog, "u_fog"), fog);
    glUniform3f(I.uloc(prog, "u_water"), kWaterColour[0], kWaterColour[1], kWaterColour[2]);
  };

  // ship
  {
    const double c = std::cos(s.ship.psi), sn = std::sin(s.ship.psi);
    M4 model = M4::Identity();
    model(0, 0) = float(c);
    model(0, 1) = float(-sn);
    model(1, 0) = float(sn);
    model(1, 1) = float(c);
    model(0, 3) = float(s.ship.x - o.x());
    model(1, 3) = float(s.ship.y - o.y());
    use(I.solid, model);
    glBindVertexArray(I.ship_vao);
    glDrawArrays(GL_TRIANGLES, 0, I.ship_vertices);
  }
  glBindVertexArray(I.dyn_vao);
  glBindBuffer(GL_ARRAY_BUFFER, I.dyn_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(d.size() * sizeof(Vertex)), d.data(), GL_STREAM_DRAW);
  // walls and pieces
  use(I.solid, identity);
  if (parts.vlit_first > 0) glDrawArrays(GL_TRIANGLES, 0, parts.vlit_first);
  if (solid_count > parts.vlit_first) {
    use(I.vlit, identity);
    glDrawArrays(GL_TRIANGLES, parts.vlit_first, solid_count - parts.vlit_first);
  }
  glDisable(GL_CULL_FACE);
  glEnable(GL_STENCIL_TEST);
  if (s.has_ice) {
    if (fan_count > 0) {
      // the channel into the stencil (odd cover = open water)
      use(I.flat, identity);
      glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
      glDepthMask(GL_FALSE);
      glDisable(GL_DEPTH_TEST);
      glStencilFunc(GL_ALWAYS, 0, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INVERT);
      glDrawArrays(GL_TRIANGLES, solid_count, fan_count);
      glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
      glDepthMask(GL_TRUE);
      glEnable(GL_DEPTH_TEST);
    }
    // the ice top outside the channel; its light is the same everywhere
    use(I.ice, identity);
    const float diff = std::max(0.0f, sun.z());
    const float amb[3] = {0.66f, 0.72f, 0.80f}, sunc[3] = {1.0f, 0.97f, 0.92f};
    float col[3];
    for (int k = 0; k < 3; ++k)
      col[k] = float(kIceTop[static_cast<std::size_t>(k)]) / 255.0f * (0.65f * amb[k] + 0.65f * diff * sunc[k]);
    glUniform3f(I.uloc(I.ice, "u_colour"), col[0], col[1], col[2]);
    glStencilFunc(GL_EQUAL, 0, 0xff);
    if (parts.thick_count > 0) {
      // varying ice: the shaded grid first, marking the stencil so that the
      // uniform top does not draw over it
      use(I.flat, identity);
      glStencilOp(GL_KEEP, GL_KEEP, GL_INCR);
      glDrawArrays(GL_TRIANGLES, parts.thick_first, parts.thick_count);
      use(I.ice, identity);
      glUniform3f(I.uloc(I.ice, "u_colour"), col[0], col[1], col[2]);
    }
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
    glDrawArrays(GL_TRIANGLES, top_first, 6);
  }
  glDisable(GL_STENCIL_TEST);
  // the physics in colour: unlit marks, the side band with the depth test,
  // the rest over everything
  use(I.flat, identity);
  if (parts.marks_count > 0) glDrawArrays(GL_TRIANGLES, parts.marks_first, parts.marks_count);
  if (parts.over_count > 0) {
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glDrawArrays(GL_TRIANGLES, parts.over_first, parts.over_count);
    glDisable(GL_BLEND);
    glEnable(GL_DEPTH_TEST);
  }

}

/// The 2-D overlay over the frame (overlay.cpp builds it).
void Renderer::Impl::draw_overlay(const RenderScene& s, int w, int h) {
  Impl& I = *this;
  I.build_overlay(s, w, h);
  glDisable(GL_DEPTH_TEST);
  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  glUseProgram(I.overlay_solid);
  glUniform2f(I.uloc(I.overlay_solid, "u_size"), float(w), float(h));
  glUseProgram(I.overlay);
  glUniform2f(I.uloc(I.overlay, "u_size"), float(w), float(h));
  glUniform1i(I.uloc(I.overlay, "u_font"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, I.font_tex);
  glBindVertexArray(I.ov_vao);
  glBindBuffer(GL_ARRAY_BUFFER, I.ov_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(I.ov.size() * sizeof(OverlayVertex)), I.ov.data(), GL_STREAM_DRAW);
  // in the order built (blending), in runs of glyphs (hx < 0) and of plain quads
  const std::size_t n = I.ov.size();
  GLuint current = 0;
  for (std::size_t first = 0; first < n;) {
    const bool glyph = I.ov[first].hx < 0;
    std::size_t end = first;
    while (end < n && (I.ov[end].hx < 0) == glyph) end += 3;   // whole triangles
    end = std::min(end, n);
    const GLuint prog = glyph ? I.overlay : I.overlay_solid;
    if (prog != current) glUseProgram(prog);
    current = prog;
    glDrawArrays(GL_TRIANGLES, static_cast<GLint>(first), static_cast<GLsizei>(end - first));
    first = end;
  }
}

/// Resolves the multisampled frame; later drawing (the overlay) goes to the
/// resolved one.
void Renderer::Impl::resolve(const RenderOptions& opt) {
  Impl& I = *this;
  if (opt.samples <= 0) return;
  const int w = opt.width, h = opt.height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, I.fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, I.resolve_fbo);
  glBlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, I.resolve_fbo);
}

/// Reads the (resolved) frame into `image`.
void Renderer::Impl::read_back(const RenderOptions& opt, Image& image) {
  Impl& I = *this;
  const int w = opt.width, h = opt.height;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, opt.samples > 0 ? I.resolve_fbo : I.fbo);
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  if (const GLenum e = glGetError(); e != GL_NO_ERROR)
    throw std::runtime_error("render: OpenGL error " + std::to_string(e) + " while drawing");
}

void Renderer::Impl::draw_view(const RenderScene& s, int view_index, int x0, int y0, int w, int h,
                               const Eigen::Vector3f& sky, bool cleared) {
  FrameView v = frame_view(s, w, h);                                  // camera
  v.x0 = x0;
  v.y0 = y0;
  const OcclusionMap* occ = cull_hidden ? occlusion_map(s, view_index, w, h) : nullptr;   // a camera fixed to the ship
  const DynamicParts parts = build_dynamic_geometry(s, dyn, occ);     // walls, pieces | channel | ice top | marks
  triangles += static_cast<std::size_t>(ship_vertices + parts.solid_count) / 3;
  glViewport(x0, y0, w, h);
  clear_background(v, sky, cleared);                                  // water and sky
  draw_scene(s, v, parts, sky);                                       // ship, ice, channel, marks
}

const Image& Renderer::draw(const RenderScene& s) {
  Impl& I = *impl_;
  I.make_current();
  I.cull_hidden = opt_.cull_hidden;
  glBindFramebuffer(GL_FRAMEBUFFER, I.fbo);
  const Eigen::Vector3f sky(0.74f, 0.81f, 0.88f);
  I.triangles = 0;
  if (s.panels.empty()) {
    I.draw_view(s, 0, 0, 0, opt_.width, opt_.height, sky, false);
  } else {
    // split layout: the frame cleared once, then the panels' viewports
    // (rows from the top: the projection's y flip makes framebuffer rows
    // image rows), the rest dark
    clear_outside(s.panels, opt_.width, opt_.height);
    for (std::size_t i = 0; i < s.panels.size(); ++i) {
      const RenderScene& p = s.panels[i];
      const PixelRect r = p.viewport;
      if (r.w <= 0 || r.h <= 0) continue;
      I.draw_view(p, 1 + static_cast<int>(i), r.x, r.y, r.w, r.h, sky, true);
    }
  }
  glDisable(GL_SCISSOR_TEST);
  glViewport(0, 0, opt_.width, opt_.height);
  last_triangles_ = I.triangles;
  // the overlay after the resolve, one sample a pixel: its panels are
  // pixel-aligned, its glyphs carry their own coverage and its lines work
  // theirs out (with multisampling it was a tenth of the split layout's cost)
  I.resolve(opt_);
  if (opt_.overlay && I.font) I.draw_overlay(s, opt_.width, opt_.height);   // text and plots
  glDisable(GL_BLEND);
  glBindVertexArray(0);
  I.read_back(opt_, image_);                                         // read the pixels
  return image_;
}

}  // namespace levelice::render
