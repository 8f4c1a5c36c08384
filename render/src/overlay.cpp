// The 2-D overlay of a frame: the text lines, the surge-force plot and its
// axes, built as triangles in pixel coordinates (Renderer::Impl::build_overlay).
#include "renderer_impl.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace levelice::render {

using detail::OverlayVertex;

// The overlay is drawn without multisampling (after the resolve): a plain
// quad is drawn a pixel larger all round and carries each corner's offset
// from its middle and its half sides, from which the shader works out how
// much of each pixel it covers (kOverlaySolidFragment).
// A line's ends are not softened (hard along it: the segments of a polyline
// meet without a gap).
void Renderer::Impl::quad(float cx, float cy, float tx, float ty, float hx, float hy, const Rgba& c, bool soft_ends) {
  // (tx, ty): unit vector along the first side; the second is across it
  const float ex = soft_ends ? hx + 1.0f : hx, ey = hy + 1.0f;
  const float shader_hx = soft_ends ? hx : 1e6f;
  auto corner = [&](float su, float sv) {
    const float u = su * ex, v = sv * ey;
    return OverlayVertex{cx + u * tx - v * ty, cy + u * ty + v * tx, u, v, shader_hx, hy, {c[0], c[1], c[2], c[3]}};
  };
  const OverlayVertex a = corner(-1, -1), b = corner(1, -1), d = corner(1, 1), e = corner(-1, 1);
  ov.insert(ov.end(), {a, b, d, a, d, e});
}

void Renderer::Impl::rect(float x0, float y0, float x1, float y1, const Rgba& c) {
  quad(0.5f * (x0 + x1), 0.5f * (y0 + y1), 1.0f, 0.0f, 0.5f * std::abs(x1 - x0), 0.5f * std::abs(y1 - y0), c, true);
}

void Renderer::Impl::line(float x0, float y0, float x1, float y1, float width, const Rgba& c) {
  const float dx = x1 - x0, dy = y1 - y0;
  const float len = std::sqrt(dx * dx + dy * dy);
  if (len <= 0) return;
  quad(0.5f * (x0 + x1), 0.5f * (y0 + y1), dx / len, dy / len, 0.5f * len, 0.5f * width, c, false);
}

// digits and the figure space all advance as far as '0' (tabular figures)
namespace {
bool tabular(char32_t cp) { return (cp >= U'0' && cp <= U'9') || cp == U'\u2007'; }
}  // namespace

float Renderer::Impl::text_width(const std::string& s) const {
  float w = 0;
  for (char32_t cp : decode_utf8(s)) w += static_cast<float>(tabular(cp) ? font->glyph(U'0').advance : font->glyph(cp).advance);
  return w;
}

// `y` is the baseline, px from the top
void Renderer::Impl::text(const std::string& s, float x, float y, const Rgba& c) {
  const float iw = 1.0f / static_cast<float>(font->width()), ih = 1.0f / static_cast<float>(font->height());
  float pen = std::round(x);
  const float base = std::round(y);
  const int digit = font->glyph(U'0').advance;
  for (char32_t cp : decode_utf8(s)) {
    const Glyph& g = font->glyph(cp);
    const int advance = tabular(cp) ? digit : g.advance;
    const float shift = std::round(0.5f * static_cast<float>(advance - g.advance));
    if (g.w > 0 && g.h > 0 && cp != U'\u2007') {
      const float x0 = pen + shift + static_cast<float>(g.left), y0 = base - static_cast<float>(g.top);
      const float x1 = x0 + static_cast<float>(g.w), y1 = y0 + static_cast<float>(g.h);
      const float u0 = static_cast<float>(g.x) * iw, v0 = static_cast<float>(g.y) * ih;
      const float u1 = static_cast<float>(g.x + g.w) * iw, v1 = static_cast<float>(g.y + g.h) * ih;
      const OverlayVertex a{x0, y0, u0, v0, -1, -1, {c[0], c[1], c[2], c[3]}},
          b{x1, y0, u1, v0, -1, -1, {c[0], c[1], c[2], c[3]}}, d{x1, y1, u1, v1, -1, -1, {c[0], c[1], c[2], c[3]}},
          e{x0, y1, u0, v1, -1, -1, {c[0], c[1], c[2], c[3]}};
      ov.insert(ov.end(), {a, b, d, a, d, e});
    }
    pen += static_cast<float>(advance);
  }
}

namespace {
std::string number_label(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.0f", v);
  return buf;
}
double nice_floor(double v) {
  if (v <= 0) return 1;
  const double p = std::pow(10.0, std::floor(std::log10(v)));
  for (double m : {5.0, 2.0, 1.0})
    if (m * p <= v) return m * p;
  return p;
}
const Rgba kPanel{8, 18, 28, 150}, kWhite{255, 255, 255, 255}, kShadow{0, 0, 0, 170};
}  // namespace

/// One plot in [x0, x1] x [y0, y1] px: a fixed axis, the band of the values
/// per column, the running mean, the reference lines.
void Renderer::Impl::plot(const PlotSeries& p, float px0, float py0, float px1, float py1, double time, double span) {
  const float lh = static_cast<float>(font->line_height());
  const float pad = std::round(0.4f * lh);
  const float asc = static_cast<float>(font->ascender());
  const float H = static_cast<float>(std::max(1.0f, py1 - py0));
  rect(px0, py0, px1, py1, kPanel);
  text(p.title, px0 + pad, py0 + pad + asc, kWhite);
  const float ax0 = px0 + pad + text_width("0000") + pad * 0.5f;
  const float ax1 = px1 - pad;
  const float ay0 = py0 + pad + lh + 0.2f * lh;     // top of the plot area
  const float ay1 = py1 - pad - lh;                 // bottom
  if (ay1 <= ay0 + 4) return;
  const Rgba grid{255, 255, 255, 60}, axis{255, 255, 255, 140}, trace{255, 196, 64, 255}, mean{255, 255, 255, 255};
  const float lw = std::max(1.0f, lh / 14.0f);
  const double vmin = p.vmin, vmax = p.vmax > p.vmin ? p.vmax : p.vmin + 1;
  auto X = [&](double t) { return ax0 + static_cast<float>((t - (time - span)) / span) * (ax1 - ax0); };
  auto Y = [&](double v) {
    const double c = std::clamp(v, vmin, vmax);
    return ay1 - static_cast<float>((c - vmin) / (vmax - vmin)) * (ay1 - ay0);
  };
  const float label_x = px0 + pad;
  if (p.tick > 0) {
    const int n = static_cast<int>(std::floor((vmax - vmin) / p.tick + 1e-9));
    const int every = (ay1 - ay0) / static_cast<float>(std::max(n, 1)) < 1.1f * lh ? 2 : 1;
    for (int k = 0; k <= n; ++k) {
      const double v = vmin + k * p.tick;
      line(ax0, Y(v), ax1, Y(v), lw, std::abs(v) < 1e-9 ? axis : grid);
      if (k % every == 0 || k == n) text(number_label(v), label_x, Y(v) + asc / 2, kWhite);
    }
  }
  line(ax0, ay0, ax0, ay1, lw, axis);
  std::string left(1, '-');
  left += number_label(span);
  left += " s";
  text(left, ax0, py1 - pad, kWhite);
  text("now", ax1 - text_width("now"), py1 - pad, kWhite);
  // one bar from the least to the largest value per column (the force is
  // spiky: the band is what one can read at this size)
  const float col_w = std::max(2.0f, std::round(H / 90.0f));
  const int columns = std::max(1, static_cast<int>((ax1 - ax0) / col_w));
  std::vector<double> lo(static_cast<std::size_t>(columns), 1e300), hi(static_cast<std::size_t>(columns), -1e300);
  for (const Vec2& q : p.samples) {
    if (q.x() < time - span) continue;
    const int c = static_cast<int>((X(q.x()) - ax0) / col_w);
    if (c < 0 || c >= columns) continue;
    lo[static_cast<std::size_t>(c)] = std::min(lo[static_cast<std::size_t>(c)], q.y());
    hi[static_cast<std::size_t>(c)] = std::max(hi[static_cast<std::size_t>(c)], q.y());
  }
  for (int c = 0; c < columns; ++c) {
    if (lo[static_cast<std::size_t>(c)] > hi[static_cast<std::size_t>(c)]) continue;
    // on whole pixels across, so that neighbouring bars leave no seam
    const float x0 = std::round(ax0 + static_cast<float>(c) * col_w), x1 = std::round(ax0 + static_cast<float>(c + 1) * col_w);
    rect(x0, Y(hi[static_cast<std::size_t>(c)]) - 0.5f * lw, x1, Y(lo[static_cast<std::size_t>(c)]) + 0.5f * lw, trace);
  }
  // the references: dashed lines, labelled at the right
  const Rgba ref_col[2] = {{120, 220, 255, 255}, {140, 255, 140, 255}};
  for (std::size_t r = 0; r < p.references.size(); ++r) {
    const float y = Y(p.references[r].value);
    const Rgba& c = ref_col[r % 2];
    for (float x = ax0; x < ax1; x += 10) line(x, y, std::min(x + 6, ax1), y, lw * 1.5f, c);
    // the first labelled above its line at the right, the second below its line at the left
    const float tw = text_width(p.references[r].label);
    const float ty = r % 2 == 0 ? y - 0.25f * lh : y + asc + 0.1f * lh;
    const float tx = r % 2 == 0 ? ax1 - tw - pad : ax0 + pad;
    text(p.references[r].label, tx + 1, ty + 1, kShadow);
    text(p.references[r].label, tx, ty, c);
  }
  // the running mean over mean_window (the samples are at a fixed step)
  if (p.mean_window > 0 && p.samples.size() > 1) {
    std::size_t a = 0;
    double sum = 0;
    float last_x = 0, last_y = 0;
    bool have = false;
    for (std::size_t b = 0; b < p.samples.size(); ++b) {
      sum += p.samples[b].y();
      while (p.samples[a].x() < p.samples[b].x() - p.mean_window + 1e-9) sum -= p.samples[a++].y();
      const double t = p.samples[b].x();
      if (t < time - span || p.samples[b].x() - p.samples.front().x() < p.mean_window - 0.06) continue;
      const float x = X(t), y = Y(sum / static_cast<double>(b - a + 1));
      if (have && x - last_x >= 2.0f) {
        line(last_x, last_y, x, y, lw * 2.0f, mean);
        last_x = x;
        last_y = y;
      } else if (!have) {
        last_x = x;
        last_y = y;
        have = true;
      }
    }
    const std::string ml = number_label(p.mean_window) + " s mean";
    text(ml, px1 - pad - text_width(ml), py0 + pad + asc, mean);
  }
}

/// Scale bar and north arrow of a top view, its caption.
void Renderer::Impl::view_decorations(const RenderScene& v, int w, int h) {
  const PixelRect r = v.viewport.w > 0 ? v.viewport : PixelRect{0, 0, w, h};
  const float lh = static_cast<float>(font->line_height());
  const float asc = static_cast<float>(font->ascender());
  const float m = std::round(0.02f * static_cast<float>(h));
  if (!v.label.empty()) {
    const float tw = text_width(v.label);
    rect(static_cast<float>(r.x) + m, static_cast<float>(r.y) + m, static_cast<float>(r.x) + m + tw + lh * 0.8f,
         static_cast<float>(r.y) + m + 1.3f * lh, kPanel);
    text(v.label, static_cast<float>(r.x) + m + 0.4f * lh, static_cast<float>(r.y) + m + 0.25f * lh + asc, kWhite);
  }
  if (!v.scale_and_north || !v.camera.orthographic) return;
  const double m_per_px = v.camera.ortho_height / static_cast<double>(r.h);
  // scale bar: a round length near a fifth of the width, bottom left
  const double len_m = nice_floor(0.2 * r.w * m_per_px);
  const float len_px = static_cast<float>(len_m / m_per_px);
  const float bx = static_cast<float>(r.x) + m + 0.5f * lh, by = static_cast<float>(r.y + r.h) - m - 0.6f * lh;
  rect(bx - 0.4f * lh, by - 1.6f * lh, bx + len_px + 0.4f * lh + text_width("0000 m"), by + 0.5f * lh, kPanel);
  const float lw = std::max(2.0f, lh / 7.0f);
  line(bx, by, bx + len_px, by, lw, kWhite);
  line(bx, by - 0.3f * lh, bx, by + 0.2f * lh, lw, kWhite);
  line(bx + len_px, by - 0.3f * lh, bx + len_px, by + 0.2f * lh, lw, kWhite);
  line(bx + 0.5f * len_px, by - 0.2f * lh, bx + 0.5f * len_px, by + 0.1f * lh, lw * 0.6f, kWhite);
  text(number_label(len_m) + " m", bx, by - 0.45f * lh, kWhite);
  // north arrow, top right: E's +y on the screen (camera up u: north is (-ux, -uy) in image x, y)
  const Eigen::Vector2d u(v.camera.up.x(), v.camera.up.y());
  const Eigen::Vector2d nd = u.norm() > 1e-9 ? Eigen::Vector2d(-u.x(), -u.y()).normalized() : Eigen::Vector2d(0, -1);
  const float cx = static_cast<float>(r.x + r.w) - m - 1.6f * lh, cy = static_cast<float>(r.y) + m + 1.8f * lh;
  rect(cx - 1.3f * lh, cy - 1.5f * lh, cx + 1.3f * lh, cy + 1.5f * lh, kPanel);
  const float L = 1.0f * lh;
  const float tx = cx + static_cast<float>(nd.x()) * L, ty = cy + static_cast<float>(nd.y()) * L;
  const float bxx = cx - static_cast<float>(nd.x()) * L, byy = cy - static_cast<float>(nd.y()) * L;
  line(bxx, byy, tx, ty, lw, kWhite);
  const float hx = -static_cast<float>(nd.y()), hy = static_cast<float>(nd.x());   // across the arrow
  line(tx, ty, tx - 0.45f * L * static_cast<float>(nd.x()) + 0.35f * L * hx, ty - 0.45f * L * static_cast<float>(nd.y()) + 0.35f * L * hy, lw, kWhite);
  line(tx, ty, tx - 0.45f * L * static_cast<float>(nd.x()) - 0.35f * L * hx, ty - 0.45f * L * static_cast<float>(nd.y()) - 0.35f * L * hy, lw, kWhite);
  const float nx = cx - static_cast<float>(nd.x()) * 1.05f * L, ny = cy - static_cast<float>(nd.y()) * 1.05f * L;
  text("N", tx + static_cast<float>(nd.x()) * 0.1f * L - 0.5f * text_width("N") + (nx - nx),
       ty + static_cast<float>(nd.y()) * 0.1f * L + (nd.y() > 0 ? asc : 0.0f) + (ny - ny), Rgba{255, 90, 90, 255});
}

void Renderer::Impl::build_overlay(const RenderScene& s, int w, int h) {
  ov.clear();
  const float W = static_cast<float>(w), H = static_cast<float>(h);
  const float m = std::round(0.02f * H);
  const float lh = static_cast<float>(font->line_height());
  const float pad = std::round(0.4f * lh);
  // text panel, top left
  float tw = 0;
  for (const std::string& l : s.lines) tw = std::max(tw, text_width(l));
  if (!s.lines.empty()) {
    rect(m, m, m + tw + 2 * pad, m + lh * static_cast<float>(s.lines.size()) + 2 * pad - 0.2f * lh, kPanel);
    float y = m + pad + static_cast<float>(font->ascender());
    for (const std::string& l : s.lines) {
      text(l, m + pad + 1, y + 1, kShadow);
      text(l, m + pad, y, kWhite);
      y += lh;
    }
  }
  // the views' scale bars, north arrows, captions
  if (s.panels.empty()) view_decorations(s, w, h);
  for (const RenderScene& p : s.panels) view_decorations(p, w, h);
  // the line-load colour bar, under the text panel
  bool bar = s.colour_bar;
  for (const RenderScene& p : s.panels) bar = bar || p.colour_bar;
  if (bar && h >= 180) {
    const float bx = m, by = m + lh * static_cast<float>(s.lines.size()) + 2 * pad + 0.4f * lh;
    const float bw = std::max(120.0f, std::round(0.22f * W)), bh = std::round(0.6f * lh);
    rect(bx, by, bx + bw + 2 * pad, by + 3.6f * lh + bh, kPanel);
    const std::string title = "waterline ice load, kN/m";
    text(title, bx + pad, by + pad + static_cast<float>(font->ascender()), kWhite);
    const float y0 = by + pad + 1.1f * lh;
    const int n = 32;
    for (int k = 0; k < n; ++k) {
      const float x0 = bx + pad + bw * static_cast<float>(k) / n, x1 = bx + pad + bw * static_cast<float>(k + 1) / n;
      rect(x0, y0, x1 + 0.5f, y0 + bh, detail::load_colour((k + 0.5) / n));
    }
    const double vmax = s.panels.empty() ? s.line_load_max : s.panels.front().line_load_max;
    const float ly = y0 + bh + static_cast<float>(font->ascender()) + 0.1f * lh;
    text("0", bx + pad, ly, kWhite);
    const std::string mid = number_label(vmax / 2), top = number_label(vmax) + "+";
    text(mid, bx + pad + 0.5f * bw - 0.5f * text_width(mid), ly, kWhite);
    text(top, bx + pad + bw - text_width(top), ly, kWhite);
    // the contact colour
    const std::string cn = "ice edge nodes in contact";
    const float cy = ly + 0.3f * lh;
    rect(bx + pad, cy, bx + pad + 0.6f * lh, cy + 0.6f * lh, Rgba{0, 255, 240, 255});
    text(cn, bx + pad + 0.9f * lh, cy + 0.6f * lh, kWhite);
  }
  // plots: stacked in plot_area, or bottom right (not on small frames: not legible)
  if (s.plots.empty()) return;
  if (s.plot_area.w > 0) {
    const PixelRect a = s.plot_area;
    const float each = static_cast<float>(a.h) / static_cast<float>(s.plots.size());
    for (std::size_t i = 0; i < s.plots.size(); ++i) {
      const float y0 = static_cast<float>(a.y) + each * static_cast<float>(i);
      plot(s.plots[i], static_cast<float>(a.x) + 0.5f * m, y0 + 0.5f * m, static_cast<float>(a.x + a.w) - 0.5f * m,
           y0 + each - 0.5f * m, s.time, s.plot_span);
    }
    return;
  }
  if (h < 360) return;
  const float pw = std::round(0.30f * W);
  const float ph = std::round((s.plots.size() > 1 ? 0.19f : 0.24f) * H);
  for (std::size_t i = 0; i < s.plots.size(); ++i) {
    const float py1 = H - m - static_cast<float>(s.plots.size() - 1 - i) * (ph + 0.5f * m);
    plot(s.plots[i], W - m - pw, py1 - ph, W - m, py1, s.time, s.plot_span);
  }
}

}  // namespace levelice::render
