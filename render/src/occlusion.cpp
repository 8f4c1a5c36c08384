// Occlusion culling behind the ship for cameras fixed to it (renderer_impl.hpp,
// OcclusionMap): the ship's depth is drawn once per camera, without
// multisampling, read back and kept as tiles of its farthest point; a piece
// or a run of wall whose bounding box lies wholly behind the ship (or
// outside the view) is not drawn.  The test is conservative: a tile counts
// only where the ship covers it and 2 px around it (the multisampled frame
// samples off the pixel centres), the box's projection is widened by 1 px,
// and the box must be farther than the ship by 5 cm plus 0.2 % of its distance.
#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace levelice::render {

using namespace detail;

std::array<double, OcclusionMap::kKey> OcclusionMap::key_of(const RenderScene& s, int w, int h) {
  const Camera& cam = s.camera;
  const double c = std::cos(s.ship.psi), sn = std::sin(s.ship.psi);
  auto body = [&](const Eigen::Vector3d& p, bool direction) {
    const double dx = p.x() - (direction ? 0.0 : s.ship.x), dy = p.y() - (direction ? 0.0 : s.ship.y);
    return Eigen::Vector3d(c * dx + sn * dy, -sn * dx + c * dy, p.z());
  };
  const Eigen::Vector3d e = body(cam.eye, false), t = body(cam.target, false), u = body(cam.up, true);
  return {e.x(), e.y(), e.z(), t.x(), t.y(), t.z(), u.x(), u.y(), u.z(), cam.orthographic ? 1.0 : 0.0,
          cam.orthographic ? 0.0 : cam.fov_y, cam.orthographic ? cam.ortho_height : 0.0, cam.near_m, cam.far_m,
          double(w), double(h)};
}

bool OcclusionMap::same(const std::array<double, kKey>& a, const std::array<double, kKey>& b, double tol) {
  for (int i = 0; i < kKey; ++i)
    if (!(std::abs(a[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]) <= tol)) return false;
  return true;
}

bool OcclusionMap::hides(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi) const {
  float x0 = std::numeric_limits<float>::max(), y0 = x0, x1 = -x0, y1 = -x0, dist = x0;
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector4f p((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(), (k & 4) ? hi.z() : lo.z(), 1.0f);
    const Eigen::Vector4f q = viewproj * p;
    if (perspective && !(q.w() > 1e-3f)) return false;   // at or behind the eye: not tested
    const float wx = (q.x() / q.w() + 1.0f) * 0.5f * float(w), wy = (q.y() / q.w() + 1.0f) * 0.5f * float(h);
    x0 = std::min(x0, wx);
    x1 = std::max(x1, wx);
    y0 = std::min(y0, wy);
    y1 = std::max(y1, wy);
    dist = std::min(dist, -(view.row(2).dot(p)));
  }
  if (!(x1 >= x0 && y1 >= y0)) return false;   // NaN
  // the projection of the box lies in that of its corners (all in front of the eye)
  x0 -= 1.0f;
  y0 -= 1.0f;
  x1 += 1.0f;
  y1 += 1.0f;
  if (x1 < 0.0f || y1 < 0.0f || x0 >= float(w) || y0 >= float(h)) return true;   // outside the view
  const int tx0 = std::max(0, int(x0) / kTile), ty0 = std::max(0, int(y0) / kTile);
  const int tx1 = std::min(tiles_x - 1, int(std::min(x1, float(w - 1))) / kTile);
  const int ty1 = std::min(tiles_y - 1, int(std::min(y1, float(h - 1))) / kTile);
  const float need = dist - (0.05f + 0.002f * std::abs(dist));
  for (int ty = ty0; ty <= ty1; ++ty)
    for (int tx = tx0; tx <= tx1; ++tx) {
      const float f = tile_far[static_cast<std::size_t>(ty * tiles_x + tx)];
      if (!(f >= 0.0f && f < need)) return false;
    }
  return true;
}

OcclusionMap Renderer::Impl::make_occlusion_map(const std::array<double, OcclusionMap::kKey>& key, int w, int h) {
  OcclusionMap m;
  m.key = key;
  m.w = w;
  m.h = h;
  m.tiles_x = (w + OcclusionMap::kTile - 1) / OcclusionMap::kTile;
  m.tiles_y = (h + OcclusionMap::kTile - 1) / OcclusionMap::kTile;
  m.perspective = key[9] == 0.0;
  const float n = float(key[12]), f = float(key[13]);
  const float aspect = float(w) / float(h);
  auto v3 = [&](int i) {
    return V3f(float(key[static_cast<std::size_t>(i)]), float(key[static_cast<std::size_t>(i + 1)]),
               float(key[static_cast<std::size_t>(i + 2)]));
  };
  const V3f eye = v3(0), target = v3(3), up = v3(6);
  const M4 proj = m.perspective ? perspective(float(key[10]), aspect, n, f)
                                : orthographic(float(key[11]) * aspect / 2, float(key[11]) / 2, n, f);
  M4 flip = M4::Identity();
  flip(1, 1) = -1;   // as in the frame (frame_view)
  m.view = look_at(eye, target, up);
  m.viewproj = flip * proj * m.view;

  // the ship's depth, one sample per pixel, in a depth-only target
  if (!occ_fbo) glGenFramebuffers(1, &occ_fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, occ_fbo);
  if (occ_w != w || occ_h != h) {
    if (occ_rb) glDeleteRenderbuffers(1, &occ_rb);
    glGenRenderbuffers(1, &occ_rb);
    glBindRenderbuffer(GL_RENDERBUFFER, occ_rb);
    glRenderbufferStorage(GL_RENDERBUFFER, GL_DEPTH_COMPONENT32F, w, h);
    glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, occ_rb);
    glDrawBuffer(GL_NONE);
    glReadBuffer(GL_NONE);
    occ_w = w;
    occ_h = h;
  }
  glViewport(0, 0, w, h);
  glDisable(GL_SCISSOR_TEST);
  glDisable(GL_STENCIL_TEST);
  glDisable(GL_BLEND);
  glDepthMask(GL_TRUE);
  glClearDepth(1.0);
  glClear(GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glFrontFace(GL_CW);   // as in draw_scene (the y flip reverses the winding)
  glUseProgram(flat);
  const M4 identity = M4::Identity();
  glUniformMatrix4fv(uloc(flat, "u_viewproj"), 1, GL_FALSE, m.viewproj.data());
  glUniformMatrix4fv(uloc(flat, "u_model"), 1, GL_FALSE, identity.data());
  glBindVertexArray(ship_vao);
  glDrawArrays(GL_TRIANGLES, 0, ship_vertices);
  std::vector<float> depth(static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);

  // distance along the view axis, or -1 where the ship is not drawn
  for (float& d : depth) {
    if (!(d < 1.0f)) {
      d = -1.0f;
      continue;
    }
    const float z = 2.0f * d - 1.0f;
    d = m.perspective ? 2.0f * f * n / ((f + n) - z * (f - n)) : 0.5f * (z * (f - n) + f + n);
  }
  // per tile: the farthest over the tile and kDilate px around (within the view), -1 if any is uncovered
  m.tile_far.assign(static_cast<std::size_t>(m.tiles_x) * static_cast<std::size_t>(m.tiles_y), -1.0f);
  const int t = OcclusionMap::kTile, g = OcclusionMap::kDilate;
  for (int ty = 0; ty < m.tiles_y; ++ty)
    for (int tx = 0; tx < m.tiles_x; ++tx) {
      const int x0 = std::max(0, tx * t - g), x1 = std::min(w, tx * t + t + g);
      const int y0 = std::max(0, ty * t - g), y1 = std::min(h, ty * t + t + g);
      float far = 0.0f;
      bool covered = true;
      for (int y = y0; covered && y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
          const float d = depth[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
          if (d < 0.0f) {
            covered = false;
            break;
          }
          far = std::max(far, d);
        }
      if (covered) m.tile_far[static_cast<std::size_t>(ty * m.tiles_x + tx)] = far;
    }
  return m;
}

const OcclusionMap* Renderer::Impl::occlusion_map(const RenderScene& s, int view_index, int w, int h) {
  if (view_index < 0 || view_index >= static_cast<int>(occ_last.size())) return nullptr;
  const auto vi = static_cast<std::size_t>(view_index);
  const auto key = OcclusionMap::key_of(s, w, h);
  // fixed to the ship: the same camera in the body frame as in the last frame
  const bool fixed = occ_have_last[vi] && OcclusionMap::same(key, occ_last[vi], 1e-6);
  occ_last[vi] = key;
  occ_have_last[vi] = true;
  if (!fixed) return nullptr;
  for (const OcclusionMap& m : occ_maps)
    if (OcclusionMap::same(key, m.key, 1e-4)) return &m;
  if (occ_maps.size() >= 4) occ_maps.erase(occ_maps.begin());
  occ_maps.push_back(make_occlusion_map(key, w, h));
  return &occ_maps.back();
}

}  // namespace levelice::render
