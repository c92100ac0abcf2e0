#include "sim/sensor/structured_light_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>

#include "stack/core/rng.h"
#include "stack/core/yaml_params.h"

namespace copilot::sim {
namespace {

constexpr std::uint8_t kGlassCode = static_cast<std::uint8_t>(static_cast<int>(worlds::Material::kGlass) + 1);
constexpr std::uint8_t kDarkCode = static_cast<std::uint8_t>(static_cast<int>(worlds::Material::kDark) + 1);
constexpr std::uint8_t kSpecularCode = static_cast<std::uint8_t>(static_cast<int>(worlds::Material::kSpecular) + 1);
constexpr std::size_t kGaussTableBits = 16;

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
double unit(std::uint64_t h) { return static_cast<double>(h & 0xFFFFFFFFULL) * (1.0 / 4294967296.0); }
// An approximately standard normal draw from 64 random bits: the Irwin-Hall sum
// of four 16-bit uniforms (exact mean and variance, tails cut at 3.5 sigma),
// far cheaper than an exact sampler or a table lookup that misses the cache.
double gaussian(std::uint64_t h) {
  const auto a = static_cast<double>(h & 0xFFFF) + static_cast<double>((h >> 16) & 0xFFFF) +
                 static_cast<double>((h >> 32) & 0xFFFF) + static_cast<double>(h >> 48);
  constexpr double kScale = 1.7320508075688772 / 65536.0;  // sqrt(12 / 4) per unit uniform
  return (a + 2.0) * kScale - 2.0 * 1.7320508075688772;
}

// Rounds a non-negative value to the nearest integer (std::round is a libm call on baseline x86-64).
double round_positive(double x) { return static_cast<double>(static_cast<std::int64_t>(x + 0.5)); }

// The Redwood model: 80 x 80 cells x 5 depth bins (1, 3, 5, 7, 9 m).
std::vector<float> load_redwood(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the Redwood distortion model");
  char magic[6];
  in.read(magic, 6);
  if (!in || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw std::runtime_error(path + ": not a .npy file");
  unsigned char version[2];
  in.read(reinterpret_cast<char*>(version), 2);
  std::uint32_t header_len = 0;
  if (version[0] == 1) {
    unsigned char b[2];
    in.read(reinterpret_cast<char*>(b), 2);
    header_len = static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8);
  } else {
    unsigned char b[4];
    in.read(reinterpret_cast<char*>(b), 4);
    header_len = static_cast<std::uint32_t>(b[0]) | (static_cast<std::uint32_t>(b[1]) << 8) |
                 (static_cast<std::uint32_t>(b[2]) << 16) | (static_cast<std::uint32_t>(b[3]) << 24);
  }
  std::string header(header_len, '\0');
  in.read(header.data(), header_len);
  if (header.find("'<f4'") == std::string::npos || header.find("(80, 400)") == std::string::npos ||
      header.find("'fortran_order': False") == std::string::npos) {
    throw std::runtime_error(path + ": expected little-endian float32 of shape (80, 400) in C order, header: " + header);
  }
  std::vector<float> data(80 * 400);
  in.read(reinterpret_cast<char*>(data.data()), static_cast<std::streamsize>(data.size() * sizeof(float)));
  if (!in) throw std::runtime_error(path + ": truncated data");
  return data;
}

}  // namespace

struct StructuredLightSensor::Tables {
  std::vector<float> gauss;             // standard normals, looked up by hash
  std::vector<float> redwood;           // 80 x 400
  std::vector<std::uint16_t> redwood_cell;  // per pixel: row_cell * 80 + col_cell
  std::vector<float> pattern;           // per pixel: synthetic pattern, unit RMS
  // Smooth noise: a grid of standard normals per frame, interpolated bilinearly with weights
  // normalised to unit variance. Both the weights and their norm separate into a column and a
  // row factor, so per column the grid column and two weights, per row the grid row and two.
  int grid_w{0};
  int grid_h{0};
  std::vector<std::uint32_t> col_cell, row_cell;  // grid index of the top-left neighbour (row: times grid_w)
  std::vector<float> col_weight, row_weight;      // 2 per column / row
  std::vector<float> grid;                        // per frame
  std::vector<std::uint16_t> level_mm;  // quantised disparity level k (1/8 px) -> depth in mm
};

StructuredLightParams structured_light_preset(std::string_view name) {
  StructuredLightParams p;
  p.preset = std::string(name);
  if (name == "carmine-1.09") return p;
  if (name == "quadratic" || name == "ideal") {
    p.noise = name == "quadratic";
    p.noise_correlation = 0.0;
    p.quantize = false;
    p.edges = false;
    p.shadows = false;
    p.range = false;
    p.distortion = DistortionModel::kNone;
    p.materials = false;
    p.grazing = false;
    p.base_dropout = 0.0;
    return p;
  }
  throw std::invalid_argument("sensor preset '" + std::string(name) + "': unknown (expected ideal, quadratic or carmine-1.09)");
}

void load(ParamReader& r, StructuredLightParams& p) {
  std::string preset = p.preset;
  if (r.field("preset", preset)) {
    try {
      p = structured_light_preset(preset);
    } catch (const std::invalid_argument&) {
      r.ensure(false, "preset", "expected ideal, quadratic or carmine-1.09");
    }
  }
  r.field("noise", p.noise);
  r.field("noise_k", p.noise_k);
  r.field("noise_scale", p.noise_scale);
  r.field("noise_correlation", p.noise_correlation);
  r.field("correlation_length_px", p.correlation_length_px);
  r.field("quantize", p.quantize);
  r.field("subpixel_steps", p.subpixel_steps);
  r.field("edges", p.edges);
  r.field("edge_threshold_m", p.edge_threshold_m);
  r.field("edge_threshold_k", p.edge_threshold_k);
  r.field("jitter_probability", p.jitter_probability);
  r.field("flying_probability", p.flying_probability);
  r.field("edge_hole_probability", p.edge_hole_probability);
  r.field("edge_scale", p.edge_scale);
  r.field("shadows", p.shadows);
  r.field("range", p.range);
  r.field("min_range_m", p.min_range_m);
  r.field("nominal_range_m", p.nominal_range_m);
  r.field("max_range_m", p.max_range_m);
  r.field("far_dropout", p.far_dropout);
  r.choice("distortion", p.distortion,
           {{"none", DistortionModel::kNone}, {"redwood", DistortionModel::kRedwood}, {"synthetic", DistortionModel::kSynthetic}});
  r.field("distortion_scale", p.distortion_scale);
  r.field("synthetic_amplitude_per_m", p.synthetic_amplitude_per_m);
  r.field("redwood_path", p.redwood_path);
  r.field("materials", p.materials);
  r.field("dark_dropout", p.dark_dropout);
  r.field("specular_dropout", p.specular_dropout);
  r.field("grazing", p.grazing);
  r.field("grazing_start_deg", p.grazing_start_deg);
  r.field("grazing_full_deg", p.grazing_full_deg);
  r.field("base_dropout", p.base_dropout);
  r.field("dropout_scale", p.dropout_scale);
  r.field("projector_baseline_m", p.projector_baseline_m);
  r.field("resolution_scale", p.resolution_scale);
  r.ensure(p.resolution_scale == 1.0 || p.resolution_scale == 0.5, "resolution_scale", "must be 1 (native) or 0.5 (fast)");
  r.ensure(p.noise_k >= 0.0 && p.noise_scale >= 0.0, "noise_k", "noise_k and noise_scale must be >= 0");
  r.ensure(p.noise_correlation >= 0.0 && p.noise_correlation <= 1.0, "noise_correlation", "must be in [0, 1]");
  r.ensure(p.correlation_length_px >= 1.0, "correlation_length_px", "must be >= 1");
  r.ensure(p.subpixel_steps >= 1.0, "subpixel_steps", "must be >= 1");
  r.ensure(p.min_range_m >= 0.0 && p.min_range_m < p.nominal_range_m && p.nominal_range_m < p.max_range_m,
           "max_range_m", "ranges must satisfy 0 <= min < nominal < max");
  r.ensure(p.grazing_start_deg < p.grazing_full_deg, "grazing_full_deg", "must exceed grazing_start_deg");
  r.ensure(p.projector_baseline_m > 0.0, "projector_baseline_m", "must be positive");
  for (const auto& [key, v] : {std::pair{"jitter_probability", p.jitter_probability},
                               {"flying_probability", p.flying_probability},
                               {"edge_hole_probability", p.edge_hole_probability},
                               {"far_dropout", p.far_dropout},
                               {"dark_dropout", p.dark_dropout},
                               {"specular_dropout", p.specular_dropout},
                               {"base_dropout", p.base_dropout}}) {
    r.ensure(v >= 0.0 && v <= 1.0, key, "must be in [0, 1]");
  }
}

StructuredLightSensor::StructuredLightSensor(const DepthIntrinsics& intr, const StructuredLightParams& p,
                                             std::uint64_t seed, const std::string& name)
    : intr_(intr), params_(p), seed_(seed), name_(name), tables_(std::make_unique<Tables>()) {
  Tables& t = *tables_;
  const int w = intr.width_px;
  const int h = intr.height_px;
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  Rng rng = rng_for(seed, name + "/gaussian-table");
  std::normal_distribution<double> normal(0.0, 1.0);
  t.gauss.resize(std::size_t{1} << kGaussTableBits);
  for (auto& g : t.gauss) g = static_cast<float>(normal(rng));

  if (p.distortion == DistortionModel::kRedwood) {
    t.redwood = load_redwood(p.redwood_path.empty() ? std::string(COPILOT_SOURCE_DIR "/sim/sensor/data/redwood-depth-dist-model.npy")
                                                    : p.redwood_path);
    t.redwood_cell.resize(pixels);
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const int row = std::min(79, v * 80 / h);
        const int col = std::min(79, u * 80 / w);
        t.redwood_cell[static_cast<std::size_t>(v * w + u)] = static_cast<std::uint16_t>(row * 80 + col);
      }
    }
  } else if (p.distortion == DistortionModel::kSynthetic) {
    // A smooth pattern unique to the unit: a radial bowl and a few low-frequency waves, unit RMS.
    Rng unit_rng = rng_for(stream_key(0, intr.serial), "synthetic-distortion");
    std::uniform_real_distribution<double> uni(-1.0, 1.0);
    const double radial = uni(unit_rng);
    struct Wave {
      double fx, fy, phase, amp;
    };
    std::vector<Wave> waves;
    for (int k = 0; k < 4; ++k) {
      waves.push_back({2.0 * uni(unit_rng), 2.0 * uni(unit_rng), std::numbers::pi * uni(unit_rng), uni(unit_rng)});
    }
    t.pattern.resize(pixels);
    double ss = 0.0;
    for (int v = 0; v < h; ++v) {
      for (int u = 0; u < w; ++u) {
        const double x = (u - intr.cx_px) / w;
        const double y = (v - intr.cy_px) / h;
        double val = radial * 4.0 * (x * x + y * y);
        for (const auto& wv : waves) val += wv.amp * std::cos(2.0 * std::numbers::pi * (wv.fx * x + wv.fy * y) + wv.phase);
        t.pattern[static_cast<std::size_t>(v * w + u)] = static_cast<float>(val);
        ss += val * val;
      }
    }
    const double rms = std::sqrt(ss / static_cast<double>(pixels));
    for (auto& v : t.pattern) v = static_cast<float>(v / std::max(rms, 1e-9));
  }

  // Depth of each quantised disparity level, up to well past the nearest return.
  const double fb = intr.fx_px / p.resolution_scale * p.projector_baseline_m;  // native pixels
  const auto levels = static_cast<std::size_t>(p.subpixel_steps * fb / 0.05) + 2;
  t.level_mm.resize(levels);
  t.level_mm[0] = 0;  // zero disparity: infinitely far, no return
  for (std::size_t k = 1; k < levels; ++k) {
    const double mm = std::round(1000.0 * fb * p.subpixel_steps / static_cast<double>(k));
    t.level_mm[k] = mm >= 65535.0 ? 0 : static_cast<std::uint16_t>(mm);
  }

  const double L = std::max(1.0, p.correlation_length_px * p.resolution_scale);
  t.grid_w = static_cast<int>(std::ceil(w / L)) + 2;
  t.grid_h = static_cast<int>(std::ceil(h / L)) + 2;
  t.grid.resize(static_cast<std::size_t>(t.grid_w) * static_cast<std::size_t>(t.grid_h));
  // |(1-f, f)| per axis: the four weights' norm is the product of the two.
  const auto axis = [&](int n, int stride, std::vector<std::uint32_t>& cell, std::vector<float>& weight) {
    cell.resize(static_cast<std::size_t>(n));
    weight.resize(2 * static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      const double g = k / L;
      const int k0 = static_cast<int>(g);
      const double f = g - k0;
      const double norm = std::sqrt((1 - f) * (1 - f) + f * f);
      cell[static_cast<std::size_t>(k)] = static_cast<std::uint32_t>(k0 * stride);
      weight[2 * static_cast<std::size_t>(k)] = static_cast<float>((1 - f) / norm);
      weight[2 * static_cast<std::size_t>(k) + 1] = static_cast<float>(f / norm);
    }
  };
  axis(w, 1, t.col_cell, t.col_weight);
  axis(h, t.grid_w, t.row_cell, t.row_weight);
}

StructuredLightSensor::~StructuredLightSensor() = default;

double StructuredLightSensor::axial_sigma_m(double z) const {
  return params_.noise ? params_.noise_k * params_.noise_scale * z * z : 0.0;
}

double StructuredLightSensor::sigma_z_m(double z) const {
  const double a = axial_sigma_m(z);
  return params_.noise ? std::sqrt(a * a + 1e-6 / 12.0) : 0.0;
}

double StructuredLightSensor::distortion(int u, int v, double z) const {
  const Tables& t = *tables_;
  const double s = params_.distortion_scale;
  switch (params_.distortion) {
    case DistortionModel::kNone: return 1.0;
    case DistortionModel::kSynthetic:
      return 1.0 + s * params_.synthetic_amplitude_per_m * z * t.pattern[static_cast<std::size_t>(v * intr_.width_px + u)];
    case DistortionModel::kRedwood: {
      const float* bins = &t.redwood[5u * t.redwood_cell[static_cast<std::size_t>(v * intr_.width_px + u)]];
      const double b = std::clamp((z - 1.0) / 2.0, 0.0, 4.0);
      const int k = std::min(3, static_cast<int>(b));
      const double f = b - k;
      if (bins[k] == 0.0f || bins[k + 1] == 0.0f) return 0.0;
      const double m = (1.0 - f) * bins[k] + f * bins[k + 1];
      return 1.0 + s * (m - 1.0);
    }
  }
  return 1.0;
}

void StructuredLightSensor::apply(const RenderedView& view, std::uint64_t frame_index, double stamp_s, DepthImage& out) {
  const StructuredLightParams& p = params_;
  Tables& t = *tables_;
  const int w = view.width;
  const int h = view.height;
  if (w != intr_.width_px || h != intr_.height_px) {
    throw std::invalid_argument("structured-light model of " + name_ + ": view is " + std::to_string(w) + "x" +
                                std::to_string(h) + ", the sensor " + std::to_string(intr_.width_px) + "x" +
                                std::to_string(intr_.height_px));
  }
  const auto pixels = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  out.width = w;
  out.height = h;
  out.stamp_s = stamp_s;
  out.mm.assign(pixels, 0);

  const std::uint64_t key = stream_key(seed_, name_ + "/frame/" + std::to_string(frame_index));
  const double fb = intr_.fx_px / p.resolution_scale * p.projector_baseline_m;  // native pixels
  const double step = 1.0 / p.subpixel_steps;
  // Gaussian disparity noise whose total, with quantisation, gives sigma_z = k z^2.
  const double sigma_total_px = p.noise ? p.noise_k * p.noise_scale * fb : 0.0;
  const double sigma_g = p.quantize ? std::sqrt(std::max(0.0, sigma_total_px * sigma_total_px - step * step / 12.0))
                                    : sigma_total_px;
  const double a_white = std::sqrt(1.0 - p.noise_correlation);
  const double a_smooth = std::sqrt(p.noise_correlation);
  const bool smooth = p.noise && p.noise_correlation > 0.0;
  if (smooth) {
    for (std::size_t j = 0; j < t.grid.size(); ++j) {
      t.grid[j] = t.gauss[mix64(key ^ (0xA5A5A5A5ULL + j * 0x9E3779B97F4A7C15ULL)) >> (64 - kGaussTableBits)];
    }
  }
  const double ds = p.dropout_scale;
  const double es = p.edge_scale;
  const bool redwood = p.distortion == DistortionModel::kRedwood;
  const bool synthetic = p.distortion == DistortionModel::kSynthetic;
  const double synthetic_gain = p.distortion_scale * p.synthetic_amplitude_per_m;
  const double cos_start = std::cos(p.grazing_start_deg * std::numbers::pi / 180.0);
  const double cos_full = std::cos(p.grazing_full_deg * std::numbers::pi / 180.0);
  const double inv_grazing = 1.0 / (cos_start - cos_full);
  const double far_per_m = ds * p.far_dropout / (p.max_range_m - p.nominal_range_m);
  const double keep_base = 1.0 - p.base_dropout * ds;
  const auto gw = static_cast<std::uint32_t>(t.grid_w);

  for (int v = 0; v < h; ++v) {
    const std::uint32_t row_cell = smooth ? t.row_cell[static_cast<std::size_t>(v)] : 0u;
    const float rw0 = smooth ? t.row_weight[2 * static_cast<std::size_t>(v)] : 0.0f;
    const float rw1 = smooth ? t.row_weight[2 * static_cast<std::size_t>(v) + 1] : 0.0f;
    for (int u = 0; u < w; ++u) {
      const auto i = static_cast<std::size_t>(v * w + u);
      double z = view.z_m[i];
      if (z <= 0.0) continue;
      double inv_z = view.inv_z[i];
      const std::uint64_t hsh = mix64(key + (i + 1) * 0x9E3779B97F4A7C15ULL);
      // Depth discontinuities: the neighbour that differs most.
      if (p.edges) {
        // A neighbour without a return is an edge; off the image there is no neighbour (the pixel itself).
        const float* row = &view.z_m[static_cast<std::size_t>(v) * static_cast<std::size_t>(w)];
        const float self = row[u];
        const float zn[4] = {u > 0 ? row[u - 1] : self, u + 1 < w ? row[u + 1] : self, v > 0 ? row[u - w] : self,
                             v + 1 < h ? row[u + w] : self};
        double z_other = z;
        double worst = 0.0;
        for (const float n : zn) {
          const double dz = n > 0.0f ? std::abs(static_cast<double>(n) - z) : 1e9;
          if (dz > worst) {
            worst = dz;
            z_other = n;
          }
        }
        if (worst > p.edge_threshold_m + p.edge_threshold_k * z) {
          const std::uint64_t h2 = mix64(hsh ^ 0x5DEECE66DULL);
          const double r = unit(h2);
          const double hole = p.edge_hole_probability * es;
          const double jit = hole + p.jitter_probability * es;
          const double fly = jit + p.flying_probability * es;
          if (r < hole || (z_other <= 0.0 && r < fly)) continue;
          if (r < jit) {
            z = z_other;
            inv_z = 1.0 / z;
          } else if (r < fly) {
            z = z + unit(mix64(h2)) * (z_other - z);
            inv_z = 1.0 / z;
          }
        }
      }
      if (p.shadows && !view.lit[i]) continue;
      const std::uint8_t mat = view.material[i];
      if (mat == kGlassCode) continue;  // glass drawn: the pattern does not come back
      if (p.range && (z < p.min_range_m || z > p.max_range_m)) continue;
      // Dropout: one draw against the combined probability.
      double keep = keep_base;
      if (p.range && z > p.nominal_range_m) keep *= 1.0 - far_per_m * (z - p.nominal_range_m);
      const double c = view.cos_incidence[i] * (1.0 / 255.0);
      if (p.materials) {
        if (mat == kDarkCode) keep *= 1.0 - ds * p.dark_dropout * std::min(1.0, 0.5 + 0.5 * z);
        if (mat == kSpecularCode && c < 0.95) keep *= 1.0 - ds * p.specular_dropout;
      }
      if (p.grazing && c < cos_start) {
        keep *= c <= cos_full ? 0.0 : (c - cos_full) * inv_grazing;
      }
      if (unit(hsh) >= keep) continue;
      // Irregular distortion (the depth this unit believes is z / m), then
      // disparity d = f b / (z / m).
      double m = 1.0;
      if (redwood) {
        const float* bins = &t.redwood[5u * t.redwood_cell[i]];
        const double b = std::clamp((z - 1.0) * 0.5, 0.0, 4.0);
        const int k = std::min(3, static_cast<int>(b));
        const double f = b - k;
        if (bins[k] == 0.0f || bins[k + 1] == 0.0f) continue;
        m = 1.0 + p.distortion_scale * ((1.0 - f) * bins[k] + f * bins[k + 1] - 1.0);
      } else if (synthetic) {
        m = 1.0 + synthetic_gain * z * t.pattern[i];
      }
      if (m <= 0.0) continue;
      double d = fb * m * inv_z;
      if (p.noise) {
        double n = gaussian(mix64(hsh ^ 0x2545F4914F6CDD1DULL));
        if (smooth) {
          const auto uu = static_cast<std::size_t>(u);
          const float* g = &t.grid[row_cell + t.col_cell[uu]];
          const float cw0 = t.col_weight[2 * uu], cw1 = t.col_weight[2 * uu + 1];
          const double field = rw0 * (cw0 * g[0] + cw1 * g[1]) + rw1 * (cw0 * g[gw] + cw1 * g[gw + 1]);
          n = a_white * n + a_smooth * field;
        }
        d += sigma_g * n;
      }
      if (d <= 0.0) continue;
      if (p.quantize) {
        const auto k = static_cast<std::size_t>(d * p.subpixel_steps + 0.5);
        out.mm[i] = k < t.level_mm.size() ? t.level_mm[k] : t.level_mm.back();
        continue;
      }
      const double mm = round_positive(1000.0 * fb / d);
      out.mm[i] = mm >= 65535.0 ? 0 : static_cast<std::uint16_t>(mm);
    }
  }
}

}  // namespace copilot::sim
