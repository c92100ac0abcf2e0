// The CPU backend of DepthRenderer: a scanline rasteriser of the scene's
// triangles, one thread, no driver. Per pixel it keeps the nearest triangle
// (a depth test on inverse depth, which is affine in the image for a planar
// triangle, so it is exact, not interpolated) and afterwards resolves the
// nearest triangle's material and |cos incidence| and the projector's shadow
// test once per pixel, as the EGL backend's fragment shader does per fragment.
//
// Sampling follows OpenGL's: pixel (u, v) is the ray through image point
// (u, v) of the pinhole model (u = fx x / z + cx). A pixel exactly on an edge
// shared by two triangles is covered by both (never by neither): each edge's
// crossing of a row is computed from its endpoints in one canonical order.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "sim/render/render_backend.h"
#include "stack/core/cpu_dispatch.h"
#include "stack/core/simd8.h"

namespace copilot::sim {
namespace {

struct Pass {
  int width{0};
  int height{0};
  std::vector<float> inv_z;        // the nearest surface so far (1/m); 1/far where nothing
  std::vector<std::int32_t> tri;   // its triangle, -1 where nothing (the camera's pass only)

  void clear(int w, int h, float inv_far, bool with_ids) {
    width = w;
    height = h;
    const auto n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
    inv_z.assign(n, inv_far);
    if (with_ids) tri.assign(n, -1);
  }
};

struct Point2 {
  double u, v;
};

// The ray's image-plane direction per column and row, and 1 / |ray| per pixel, for one set of intrinsics.
struct RayTable {
  DepthIntrinsics intrinsics;
  std::vector<float> x_of_u, y_of_v, inv_norm;

  void ensure(const DepthIntrinsics& in) {
    if (!inv_norm.empty() && in.width_px == intrinsics.width_px && in.height_px == intrinsics.height_px &&
        in.fx_px == intrinsics.fx_px && in.fy_px == intrinsics.fy_px && in.cx_px == intrinsics.cx_px &&
        in.cy_px == intrinsics.cy_px) {
      return;
    }
    intrinsics = in;
    x_of_u.resize(static_cast<std::size_t>(in.width_px));
    y_of_v.resize(static_cast<std::size_t>(in.height_px));
    for (int u = 0; u < in.width_px; ++u) x_of_u[static_cast<std::size_t>(u)] = static_cast<float>((u - in.cx_px) / in.fx_px);
    for (int v = 0; v < in.height_px; ++v) y_of_v[static_cast<std::size_t>(v)] = static_cast<float>((v - in.cy_px) / in.fy_px);
    inv_norm.resize(static_cast<std::size_t>(in.width_px) * static_cast<std::size_t>(in.height_px));
    for (int v = 0; v < in.height_px; ++v) {
      for (int u = 0; u < in.width_px; ++u) {
        const double x = x_of_u[static_cast<std::size_t>(u)], y = y_of_v[static_cast<std::size_t>(v)];
        inv_norm[static_cast<std::size_t>(v * in.width_px + u)] = static_cast<float>(1.0 / std::sqrt(x * x + y * y + 1.0));
      }
    }
  }
};

// x where the edge p -> q (p.v < q.v) crosses row y.
inline double edge_x(const Point2& p, const Point2& q, double y) { return p.u + (y - p.v) * (q.u - p.u) / (q.v - p.v); }

// Fills the rows of one screen triangle: inverse depth inv_z(u, v) = A u + B v + C; with_ids:
// the triangle's id too (the projector's pass needs depth only).
template <bool with_ids>
void scan_triangle(Point2 p0, Point2 p1, Point2 p2, double A, double B, double C, std::int32_t id, Pass& pass) {
  if (p1.v < p0.v) std::swap(p0, p1);
  if (p2.v < p1.v) std::swap(p1, p2);
  if (p1.v < p0.v) std::swap(p0, p1);
  if (!(p2.v > p0.v)) return;  // no height (or NaN)
  const int y_first = std::max(0, static_cast<int>(std::ceil(p0.v)));
  const int y_last = std::min(pass.height - 1, static_cast<int>(std::floor(p2.v)));
  const int w = pass.width;
  for (int y = y_first; y <= y_last; ++y) {
    const double yd = y;
    const double x_long = edge_x(p0, p2, yd);
    double x_short;
    if (yd < p1.v) {
      x_short = edge_x(p0, p1, yd);
    } else if (p2.v > p1.v) {
      x_short = edge_x(p1, p2, yd);
    } else {
      x_short = p1.u;  // the row is the flat bottom edge p1 - p2 (p2's end is x_long)
    }
    const double lo = std::min(x_long, x_short);
    const double hi = std::max(x_long, x_short);
    const int xa = std::max(0, static_cast<int>(std::ceil(lo)));
    const int xb = std::min(w - 1, static_cast<int>(std::floor(hi)));
    if (xa > xb) continue;
    float* __restrict z = pass.inv_z.data() + static_cast<std::ptrdiff_t>(y) * w;
    const auto start = static_cast<float>(A * xa + B * yd + C);
    const auto step = static_cast<float>(A);
    const int n = xb - xa + 1;
    z += xa;
    if constexpr (with_ids) {
      std::int32_t* __restrict t = pass.tri.data() + static_cast<std::ptrdiff_t>(y) * w + xa;
      for (int k = 0; k < n; ++k) {  // branch-free, so it vectorises
        const float iz = start + step * static_cast<float>(k);
        const bool nearer = iz > z[k];
        z[k] = nearer ? iz : z[k];
        t[k] = nearer ? id : t[k];
      }
    } else {
      for (int k = 0; k < n; ++k) z[k] = std::max(z[k], start + step * static_cast<float>(k));
    }
  }
}

// Rasterises one triangle (in this pass's optical frame) after clipping it at the near plane.
template <bool with_ids>
void rasterise(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c, std::int32_t id,
               const DepthIntrinsics& in, double near_m, double far_m, Pass& pass) {
  if (a.z() < near_m && b.z() < near_m && c.z() < near_m) return;
  if (a.z() > far_m && b.z() > far_m && c.z() > far_m) return;
  // The plane n . X = d: inverse depth along pixel (u, v)'s ray is (n . ray(u, v)) / d.
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double d = n.dot(a);
  if (!(std::abs(d) > 1e-12 * n.norm())) return;  // seen edge-on (or degenerate): covers no pixel
  const double A = n.x() / (in.fx_px * d);
  const double B = n.y() / (in.fy_px * d);
  const double C = (n.z() - n.x() * in.cx_px / in.fx_px - n.y() * in.cy_px / in.fy_px) / d;

  // Clip against z = near (Sutherland-Hodgman, one plane): at most four corners.
  Eigen::Vector3d poly[4];
  int count = 0;
  const Eigen::Vector3d* corners[3] = {&a, &b, &c};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d& p = *corners[i];
    const Eigen::Vector3d& q = *corners[(i + 1) % 3];
    const bool p_in = p.z() >= near_m;
    const bool q_in = q.z() >= near_m;
    if (p_in) poly[count++] = p;
    if (p_in != q_in) {
      // The crossing from the corner with the smaller index, so a shared edge gives one point.
      const Eigen::Vector3d& s = i < (i + 1) % 3 ? p : q;
      const Eigen::Vector3d& e = i < (i + 1) % 3 ? q : p;
      const double t = (near_m - s.z()) / (e.z() - s.z());
      poly[count++] = s + t * (e - s);
    }
  }
  if (count < 3) return;
  Point2 img[4];
  double u_min = 1e300, u_max = -1e300, v_min = 1e300, v_max = -1e300;
  for (int i = 0; i < count; ++i) {
    img[i] = {in.fx_px * poly[i].x() / poly[i].z() + in.cx_px, in.fy_px * poly[i].y() / poly[i].z() + in.cy_px};
    u_min = std::min(u_min, img[i].u);
    u_max = std::max(u_max, img[i].u);
    v_min = std::min(v_min, img[i].v);
    v_max = std::max(v_max, img[i].v);
  }
  if (u_max < 0.0 || v_max < 0.0 || u_min > pass.width - 1 || v_min > pass.height - 1) return;
  scan_triangle<with_ids>(img[0], img[1], img[2], A, B, C, id, pass);
  if (count == 4) scan_triangle<with_ids>(img[0], img[2], img[3], A, B, C, id, pass);
}

// The resolve's per-pixel arithmetic that needs no triangle: depth, and the projector's shadow
// test (the point in the projector's frame, its nearest texel there, and whether it is the
// projector's nearest surface). Branch-free, so it vectorises; the texel is the one gather.
struct ShadowInputs {
  const std::int32_t* tri;  // the camera pass's triangle per pixel, -1 where nothing
  const float* inv_z;       // the camera pass's inverse depth
  const float* p_inv_z;     // the projector pass's (nullptr: no projector, every hit lit)
  const float* x_of_u;
  const float* y_of_v;
  int w, h;
  float ox, oy, oz;          // the projector in the camera's optical frame
  float pfx, pfy, pcx, pcy;  // its intrinsics, + 0.5 on the centre: truncation is the nearest texel
};

// Eight pixels from row `row`'s column u on (full: all eight; else the row's last w - u < 8, the
// other lanes misses, not stored).
template <bool full>
[[gnu::always_inline]] inline void resolve8(const ShadowInputs& in, std::size_t row, int u, float y, float* __restrict z_out,
                                            float* __restrict inv_z_out, std::uint8_t* __restrict lit_out) {
  using namespace simd8;
  const std::size_t n = full ? kLanes : static_cast<std::size_t>(in.w - u);
  const std::size_t i = row + static_cast<std::size_t>(u);
  VI id = VI{} - 1;
  VF iz = VF{} + 1.0f, x{};
  std::memcpy(&id, in.tri + i, sizeof(std::int32_t) * n);
  std::memcpy(&iz, in.inv_z + i, sizeof(float) * n);
  std::memcpy(&x, in.x_of_u + u, sizeof(float) * n);
  const VI hit = id >= 0;
  const VF z = 1.0f / iz;  // no-hit pixels hold 1/far, never 0
  const VF z_hit = hit ? z : VF{};
  const VF iz_hit = hit ? iz : VF{};
  VI lit = hit;
  if (in.p_inv_z) {
    // The point in the projector's frame, its nearest texel there (truncation is floor where it
    // is used, fu, fv >= 0; elsewhere texel 0 is read and ignored), and whether it is the
    // projector's nearest surface (where the projector sees nothing, its depth is the far plane,
    // beyond every camera pixel).
    const VF px = x * z - in.ox, py = y * z - in.oy, pz = z - in.oz;
    const VF r = 1.0f / vmax(pz, VF{} + 1e-6f);
    const VF fu = in.pfx * px * r + in.pcx;
    const VF fv = in.pfy * py * r + in.pcy;
    const VI on = hit & (pz > 0.0f) & (fu >= 0.0f) & (fv >= 0.0f) & (fu < static_cast<float>(in.w)) & (fv < static_cast<float>(in.h));
    const VI ti = on ? to_int(fv) * in.w + to_int(fu) : VI{};
    VF texel;
    for (int l = 0; l < kLanes; ++l) texel[l] = in.p_inv_z[ti[l]];
    lit = on & (pz <= 1.0f / texel + (kShadowTolerance_m + kShadowTolerancePerM * pz));  // shadow_tolerance_m, per lane
  }
  std::memcpy(z_out + i, &z_hit, sizeof(float) * n);
  std::memcpy(inv_z_out + i, &iz_hit, sizeof(float) * n);
  const VB lit_bytes = __builtin_convertvector(lit & 1, VB);
  std::memcpy(lit_out + i, &lit_bytes, n);
}

COPILOT_AVX2_CLONE void resolve_depth_and_shadow(const ShadowInputs& in, float* __restrict z_out, float* __restrict inv_z_out,
                                                 std::uint8_t* __restrict lit_out) {
  for (int v = 0; v < in.h; ++v) {
    const float y = in.y_of_v[v];
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(in.w);
    int u = 0;
    for (; u + simd8::kLanes <= in.w; u += simd8::kLanes) resolve8<true>(in, row, u, y, z_out, inv_z_out, lit_out);
    if (u < in.w) resolve8<false>(in, row, u, y, z_out, inv_z_out, lit_out);
  }
}

class SoftwareBackend final : public RenderBackend {
 public:
  explicit SoftwareBackend(const SceneMesh& mesh) : mesh_(mesh) {}
  const std::string& description() const override { return description_; }
  void render(const std::vector<DrawItem>& items, const RenderRequest& req, RenderedView& out) override;

 private:
  struct Surface {
    float nx, ny, nz;  // unit normal, camera optical frame
    std::uint8_t material;
  };

  const SceneMesh& mesh_;
  std::string description_{"software rasteriser (CPU, one thread)"};
  Pass camera_;
  Pass projector_;
  RayTable rays_;
  std::vector<Surface> surfaces_;
};

void SoftwareBackend::render(const std::vector<DrawItem>& items, const RenderRequest& req, RenderedView& out) {
  const DepthIntrinsics& in = req.intrinsics;
  const DepthIntrinsics pin = projector_intrinsics(in);
  const int w = in.width_px;
  const int h = in.height_px;
  const auto inv_far = static_cast<float>(1.0 / req.far_m);
  camera_.clear(w, h, inv_far, true);
  if (req.projector) projector_.clear(w, h, inv_far, false);
  rays_.ensure(in);
  surfaces_.clear();

  // The projector's optical frame is the camera's moved by the offset (same orientation).
  const Eigen::Vector3d& o = req.projector_offset_m;
  const Eigen::Matrix4d T_camera_world = req.T_world_camera.inverse().matrix();
  for (const DrawItem& item : items) {
    const Eigen::Matrix<double, 3, 4> M = (T_camera_world * item.model).topRows<3>();
    for (std::uint32_t k = item.first; k + 3 <= item.first + item.count; k += 3) {
      Eigen::Vector3d p[3];
      for (int j = 0; j < 3; ++j) {
        const SceneVertex& sv = mesh_.vertices[mesh_.indices[k + static_cast<std::uint32_t>(j)]];
        p[j] = M * Eigen::Vector4d(sv.pos[0], sv.pos[1], sv.pos[2], 1.0);
      }
      // Every part is a closed solid with outward normals, so a face turned away from both the
      // camera and the projector is hidden behind the solid's own front faces: skip it.
      const SceneVertex& v0 = mesh_.vertices[mesh_.indices[k]];
      const Eigen::Vector3d outward = M.leftCols<3>() * Eigen::Vector3d(v0.normal[0], v0.normal[1], v0.normal[2]);
      if (outward.dot(p[0]) > 0.0 && (!req.projector || outward.dot(p[0] - o) > 0.0)) continue;
      const Eigen::Vector3d n = (p[1] - p[0]).cross(p[2] - p[0]);
      const double len = n.norm();
      if (!(len > 0.0)) continue;
      const auto id = static_cast<std::int32_t>(surfaces_.size());
      const Eigen::Vector3f nu = (n / len).cast<float>();
      surfaces_.push_back({nu.x(), nu.y(), nu.z(),
                           static_cast<std::uint8_t>(mesh_.vertices[mesh_.indices[k]].material + 0.5f)});
      rasterise<true>(p[0], p[1], p[2], id, in, req.near_m, req.far_m, camera_);
      if (req.projector) rasterise<false>(p[0] - o, p[1] - o, p[2] - o, id, pin, req.near_m, req.far_m, projector_);
    }
  }

  out.resize(w, h);
  resolve_depth_and_shadow({camera_.tri.data(), camera_.inv_z.data(), req.projector ? projector_.inv_z.data() : nullptr,
                            rays_.x_of_u.data(), rays_.y_of_v.data(), w, h, static_cast<float>(o.x()), static_cast<float>(o.y()),
                            static_cast<float>(o.z()), static_cast<float>(pin.fx_px), static_cast<float>(pin.fy_px),
                            static_cast<float>(pin.cx_px) + 0.5f, static_cast<float>(pin.cy_px) + 0.5f},
                           out.z_m.data(), out.inv_z.data(), out.lit.data());
  // Surface: the nearest triangle's material and |cos incidence| (branch-free: a miss reads surface 0
  // and is zeroed).
  if (surfaces_.empty()) surfaces_.push_back({0.0f, 0.0f, 0.0f, 0});
  const std::int32_t* __restrict tri = camera_.tri.data();
  std::uint8_t* __restrict material = out.material.data();
  std::uint8_t* __restrict cos_out = out.cos_incidence.data();
  const float* __restrict x_of_u = rays_.x_of_u.data();
  const float* __restrict inv_norm = rays_.inv_norm.data();
  const Surface* __restrict surfaces = surfaces_.data();
  for (int v = 0; v < h; ++v) {
    const float y = rays_.y_of_v[static_cast<std::size_t>(v)];
    const std::size_t row = static_cast<std::size_t>(v) * static_cast<std::size_t>(w);
    for (int u = 0; u < w; ++u) {
      const std::size_t i = row + static_cast<std::size_t>(u);
      const std::int32_t id = tri[i];
      const Surface s = surfaces[id >= 0 ? id : 0];
      const float c = std::min(1.0f, std::abs(s.nx * x_of_u[u] + s.ny * y + s.nz) * inv_norm[i]);
      material[i] = id >= 0 ? s.material : 0;
      cos_out[i] = id >= 0 ? static_cast<std::uint8_t>(c * 255.0f + 0.5f) : 0;
    }
  }
}

}  // namespace

std::unique_ptr<RenderBackend> make_software_backend(const SceneMesh& mesh) { return std::make_unique<SoftwareBackend>(mesh); }

}  // namespace copilot::sim
