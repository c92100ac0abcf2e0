#include "sim/sensor/structured_light_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>

#include "stack/core/cpu_dispatch.h"
#include "stack/core/rng.h"
#include "stack/core/simd8.h"
#include "stack/core/yaml_params.h"

namespace copilot::sim {
namespace {

using namespace simd8;  // NOLINT: this file's per-pixel loops are written in its types
using simd8::load;      // (copilot::sim::load, the parameter loader, would hide it)

constexpr std::uint8_t kGlassCode = static_cast<std::uint8_t>(static_cast<int>(worlds::Material::kGlass) + 1);
constexpr std::uint8_t kDarkCode = static_cast<std::uint8_t>(static_cast<int>(worlds::Material::kDark) + 1);
constexpr std::uint8_t kSpecularCode = static_cast<std::uint8_t>(static_cast<int>(worlds::Material::kSpecular) + 1);
constexpr std::size_t kGaussTableBits = 16;

std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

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
  std::vector<float> redwood_rows;      // per cell row (80): the Redwood bins of each column's cell (5 rows of w)
  std::vector<float> pattern;           // per pixel: synthetic pattern, unit RMS
  // Smooth noise: a grid of standard normals per frame, interpolated bilinearly with weights
  // normalised to unit variance. Both the weights and their norm separate into a column and a
  // row factor, so per column the grid column and two weights, per row the grid row and two.
  int grid_w{0};
  int grid_h{0};
  std::vector<std::uint32_t> col_cell, row_cell;  // grid index of the top-left neighbour (row: times grid_w)
  std::vector<float> col_weight, row_weight;      // 2 per column / row
  std::vector<float> grid;                        // per frame
  std::vector<std::int32_t> level_mm;   // quantised disparity level k (1/8 px) -> depth in mm (int32: a row gathers it)
  std::vector<float> grid_field;        // per frame: the grid's rows interpolated along each image row (grid_h x w)
  std::vector<float> field;             // per frame row: the smooth field at each pixel
  std::vector<std::uint8_t> edge;       // per frame row: 1 at a depth discontinuity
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
    // A cell's column depends on u only and its row on v only, so a frame row reads one cell row's bins.
    const auto wz = static_cast<std::size_t>(w);
    t.redwood_rows.resize(80 * 5 * wz);
    for (std::size_t row = 0; row < 80; ++row) {
      for (std::size_t k = 0; k < 5; ++k) {
        for (std::size_t u = 0; u < wz; ++u) {
          const std::size_t col = std::min<std::size_t>(79, u * 80 / wz);
          t.redwood_rows[(row * 5 + k) * wz + u] = t.redwood[5 * (row * 80 + col) + k];
        }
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
    t.level_mm[k] = mm >= 65535.0 ? 0 : static_cast<std::int32_t>(mm);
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

namespace {

// What one frame's pixels share: the sensor's constants and this frame's random keys.
struct FrameConstants {
  std::uint32_t key_drop, key_noise, key_edge;
  float fb;            // f b, native pixels x m
  float steps;         // sub-pixel steps per pixel of disparity
  float sigma_g;       // Gaussian disparity noise (px); 0 without noise
  float a_white, a_smooth;
  bool quantize, shadows, range, materials, grazing;
  float keep_base, far_per_m, nominal_m, min_m, max_m;
  float dark_k, specular_k;
  float cos_start, cos_full, inv_grazing;
  float distortion_scale, synthetic_gain;
  std::int32_t last_level;
  const std::int32_t* level_mm;
  const float* redwood_bins;          // this row's: 5 rows of w, bin k of pixel u at [k * w + u]
  int width;
  const float* pattern;               // this row's
  const float* field;                 // this row's smooth field
};

// The integer hash of a pixel's draws (Wellons' lowbias32): 32-bit multiplies, which vectorise.
template <class U>
[[gnu::always_inline]] inline U hash32(U x) {
  x ^= x >> 16;
  x *= 0x7FEB352DU;
  x ^= x >> 15;
  x *= 0x846CA68BU;
  x ^= x >> 16;
  return x;
}
// Uniform draws in [0, 1) from the top 24 bits (exact in a float).
[[gnu::always_inline]] inline float unit24(std::uint32_t h) {
  return static_cast<float>(static_cast<std::int32_t>(h >> 8)) * (1.0f / 16777216.0f);
}
[[gnu::always_inline]] inline VF unit24(VU h) { return to_float(reinterpret_cast<VI>(h >> 8)) * (1.0f / 16777216.0f); }
// Approximately standard normal draws: the Irwin-Hall sum of the hash's four bytes (exact mean and
// variance, tails cut at 3.45 sigma), far cheaper than an exact sampler.
[[gnu::always_inline]] inline VF gaussian32(VU h) {
  const VU sum = (h & 0xFFU) + ((h >> 8) & 0xFFU) + ((h >> 16) & 0xFFU) + (h >> 24);
  constexpr float kInvSigma = 1.0f / 147.80054f;  // sqrt(4 (256^2 - 1) / 12)
  return to_float(reinterpret_cast<VI>(sum) - 510) * kInvSigma;
}

// What the model needs of eight pixels: where they are, what the camera saw there, and the
// per-pixel tables (a row's pixels load them contiguously; scattered edge pixels one by one).
struct Pixels8 {
  VF z, inv_z;
  VU index;        // pixel index + 1 (the hash's counter)
  VI mat, cos255, lit;
  VF bins[5];      // the pixel's Redwood bins (1, 3, 5, 7, 9 m)
  VF pattern;      // the synthetic pattern
  VF field;        // the smooth noise field (unit variance)
};

// The modelled depth (mm, 0: no return) of eight pixels: dropout, the unit's distortion, disparity
// noise and quantisation.
template <DistortionModel D>
[[gnu::always_inline]] inline VI model8(const FrameConstants& c, const Pixels8& px) {
  const VF z = px.z;
  const VU h = hash32(c.key_drop + px.index * 0x9E3779B9U);
  const VI all = VI{} - 1, none = VI{};
  // Dropout: one draw against the combined probability.
  VF keep = VF{} + c.keep_base;
  keep *= (c.range ? all : none) & (z > c.nominal_m) ? 1.0f - c.far_per_m * (z - c.nominal_m) : VF{} + 1.0f;
  const VF cs = to_float(px.cos255) * (1.0f / 255.0f);
  const VI materials = c.materials ? all : none;
  keep *= materials & (px.mat == kDarkCode) ? 1.0f - c.dark_k * vmin(VF{} + 1.0f, 0.5f + 0.5f * z) : VF{} + 1.0f;
  keep *= materials & (px.mat == kSpecularCode) & (cs < 0.95f) ? VF{} + (1.0f - c.specular_k) : VF{} + 1.0f;
  const VF graze = cs <= c.cos_full ? VF{} : (cs - c.cos_full) * c.inv_grazing;
  keep *= (c.grazing ? all : none) & (cs < c.cos_start) ? graze : VF{} + 1.0f;
  VI ok = (z > 0.0f) & ((c.shadows ? none : all) | (px.lit != 0)) & (px.mat != kGlassCode) &  // glass: no pattern back
          ((c.range ? none : all) | ((z >= c.min_m) & (z <= c.max_m))) & (unit24(h) < keep);
  // Irregular distortion (the depth this unit believes is z / m), then disparity d = f b / (z / m).
  VF m = VF{} + 1.0f;
  if constexpr (D == DistortionModel::kRedwood) {
    const VF b = vmax(VF{}, vmin(VF{} + 4.0f, (z - 1.0f) * 0.5f));
    const VI k = to_int(vmin(b, VF{} + 3.0f));
    const VF f = b - to_float(k);
    const VF b0 = k == 0 ? px.bins[0] : k == 1 ? px.bins[1] : k == 2 ? px.bins[2] : px.bins[3];
    const VF b1 = k == 0 ? px.bins[1] : k == 1 ? px.bins[2] : k == 2 ? px.bins[3] : px.bins[4];
    ok &= (b0 != 0.0f) & (b1 != 0.0f);
    m = 1.0f + c.distortion_scale * ((1.0f - f) * b0 + f * b1 - 1.0f);
  } else if constexpr (D == DistortionModel::kSynthetic) {
    m = 1.0f + c.synthetic_gain * z * px.pattern;
  }
  ok &= m > 0.0f;
  // Disparity noise, white and smooth (sigma_g is 0 without noise, a_smooth 0 without correlation).
  const VF n = c.a_white * gaussian32(hash32(h ^ c.key_noise)) + c.a_smooth * px.field;
  const VF d = c.fb * m * px.inv_z + c.sigma_g * n;
  ok &= d > 0.0f;
  VI mm;
  if (c.quantize) {  // to 1/steps px: the level's depth from the table
    const VI k = to_int(vmax(VF{}, vmin(VF{} + static_cast<float>(c.last_level), d * c.steps + 0.5f)));
    for (int l = 0; l < kLanes; ++l) mm[l] = c.level_mm[k[l]];
  } else {
    mm = to_int(vmin(VF{} + 65535.0f, 1000.0f * c.fb / vmax(d, VF{} + 1e-3f) + 0.5f));
    mm = mm >= 65535 ? none : mm;
  }
  return ok ? mm : none;
}

// One row of the frame, every pixel modelled as if no depth edge were near (w a multiple of 8).
template <DistortionModel D>
[[gnu::always_inline]] inline void model_row_impl(const FrameConstants& c, const float* z, const float* inv_z,
                                                  const std::uint8_t* mat, const std::uint8_t* cos255, const std::uint8_t* lit,
                                                  std::uint32_t first_pixel, int w, std::uint16_t* out) {
  Pixels8 px{};
  const VU lane = {0, 1, 2, 3, 4, 5, 6, 7};
  for (int u = 0; u + kLanes <= w; u += kLanes) {
    px.z = load<VF>(z + u);
    px.inv_z = load<VF>(inv_z + u);
    px.index = first_pixel + static_cast<std::uint32_t>(u) + lane;
    px.mat = load_bytes(mat + u);
    px.cos255 = load_bytes(cos255 + u);
    px.lit = load_bytes(lit + u);
    if constexpr (D == DistortionModel::kRedwood) {
      for (int k = 0; k < 5; ++k) px.bins[k] = load<VF>(c.redwood_bins + k * c.width + u);
    } else if constexpr (D == DistortionModel::kSynthetic) {
      px.pattern = load<VF>(c.pattern + u);
    }
    px.field = load<VF>(c.field + u);
    store(out + u, __builtin_convertvector(model8<D>(c, px), VS));
  }
}

// Compiled for AVX2 as well as the baseline, the one chosen at load time (GCC function multi-versioning).
#define COPILOT_MODEL_ROW(NAME, KIND)                                                                                 \
  COPILOT_AVX2_CLONE void NAME(                                            \
      const FrameConstants& c, const float* z, const float* inv_z, const std::uint8_t* mat, const std::uint8_t* cos255, \
      const std::uint8_t* lit, std::uint32_t first_pixel, int w, std::uint16_t* out) {                                \
    model_row_impl<KIND>(c, z, inv_z, mat, cos255, lit, first_pixel, w, out);                                        \
  }
COPILOT_MODEL_ROW(model_row_plain, DistortionModel::kNone)
COPILOT_MODEL_ROW(model_row_redwood, DistortionModel::kRedwood)
COPILOT_MODEL_ROW(model_row_synthetic, DistortionModel::kSynthetic)
#undef COPILOT_MODEL_ROW

// Up to eight pixels of the row the constants are set for (its edge pixels whose depth an
// artefact moved, its last w % 8), at frame indices `pixel` and columns `u`, with their depth z;
// `count` lanes are written to out_mm.
template <DistortionModel D>
void model_scattered(const FrameConstants& c, const RenderedView& view, const std::uint32_t* pixel, const int* u, const float* z, int count, std::int32_t* out_mm) {
  Pixels8 px{};
  px.z = VF{};  // unused lanes: no return
  px.inv_z = VF{};
  for (int l = 0; l < count; ++l) {
    const std::size_t i = pixel[l];
    px.z[l] = z[l];
    px.inv_z[l] = z[l] > 0.0f ? 1.0f / z[l] : 0.0f;
    px.index[l] = pixel[l] + 1;
    px.mat[l] = view.material[i];
    px.cos255[l] = view.cos_incidence[i];
    px.lit[l] = view.lit[i];
    if (c.redwood_bins)
      for (int k = 0; k < 5; ++k) px.bins[k][l] = c.redwood_bins[k * c.width + u[l]];
    if (c.pattern) px.pattern[l] = c.pattern[u[l]];
    px.field[l] = c.field[u[l]];
  }
  const VI mm = model8<D>(c, px);
  for (int l = 0; l < count; ++l) out_mm[l] = mm[l];
}

// Flags the pixels of a row at a depth discontinuity: a neighbour (4-connected) that differs by
// more than the threshold, or has no return; off the image there is no neighbour.
COPILOT_AVX2_CLONE void flag_edges(const float* up, const float* row,
                                                                          const float* down, int w, float thr_m,
                                                                          float thr_k, std::uint8_t* edge) {
  const auto flag = [&](int u, float left, float right) {
    const float z = row[u];
    const auto dz = [z](float n) { return n > 0.0f ? std::abs(n - z) : 1e9f; };
    const float worst = std::max(std::max(dz(left), dz(right)), std::max(dz(up[u]), dz(down[u])));
    return static_cast<std::uint8_t>((z > 0.0f) & (worst > thr_m + thr_k * z));
  };
  if (w == 1) {
    edge[0] = flag(0, row[0], row[0]);
    return;
  }
  edge[0] = flag(0, row[0], row[1]);
  edge[w - 1] = flag(w - 1, row[w - 2], row[w - 1]);
  int u = 1;
  for (; u + kLanes < w; u += kLanes) {  // the interior, eight at a time
    const VF z = load<VF>(row + u);
    const auto dz = [&z](VF n) {
      const VF diff = n - z;
      return n > 0.0f ? vabs(diff) : VF{} + 1e9f;
    };
    const VF worst = vmax(vmax(dz(load<VF>(row + u - 1)), dz(load<VF>(row + u + 1))), vmax(dz(load<VF>(up + u)), dz(load<VF>(down + u))));
    const VI flagged = (z > 0.0f) & (worst > thr_m + thr_k * z);
    store(edge + u, __builtin_convertvector(flagged & 1, VB));
  }
  for (; u + 1 < w; ++u) edge[u] = flag(u, row[u - 1], row[u + 1]);
}

}  // namespace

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
  out.mm.resize(pixels);  // every pixel is written below

  const std::uint64_t key = stream_key(seed_, name_ + "/frame/" + std::to_string(frame_index));
  const double fb = intr_.fx_px / p.resolution_scale * p.projector_baseline_m;  // native pixels
  const double step = 1.0 / p.subpixel_steps;
  // Gaussian disparity noise whose total, with quantisation, gives sigma_z = k z^2.
  const double sigma_total_px = p.noise ? p.noise_k * p.noise_scale * fb : 0.0;
  const double sigma_g = p.quantize ? std::sqrt(std::max(0.0, sigma_total_px * sigma_total_px - step * step / 12.0))
                                    : sigma_total_px;
  const bool smooth = p.noise && p.noise_correlation > 0.0;
  if (smooth) {
    for (std::size_t j = 0; j < t.grid.size(); ++j) {
      t.grid[j] = t.gauss[mix64(key ^ (0xA5A5A5A5ULL + j * 0x9E3779B97F4A7C15ULL)) >> (64 - kGaussTableBits)];
    }
  }
  const double ds = p.dropout_scale;
  FrameConstants c{};
  c.key_drop = static_cast<std::uint32_t>(key);
  c.key_noise = static_cast<std::uint32_t>(key >> 32) | 1U;
  c.key_edge = hash32(static_cast<std::uint32_t>(key >> 32) ^ 0x5DEECE66U);
  c.fb = static_cast<float>(fb);
  c.steps = static_cast<float>(p.subpixel_steps);
  c.sigma_g = p.noise ? static_cast<float>(sigma_g) : 0.0f;
  c.a_white = static_cast<float>(std::sqrt(1.0 - p.noise_correlation));
  c.a_smooth = smooth ? static_cast<float>(std::sqrt(p.noise_correlation)) : 0.0f;
  c.quantize = p.quantize;
  c.shadows = p.shadows;
  c.range = p.range;
  c.materials = p.materials;
  c.grazing = p.grazing;
  c.keep_base = static_cast<float>(1.0 - p.base_dropout * ds);
  c.far_per_m = static_cast<float>(ds * p.far_dropout / (p.max_range_m - p.nominal_range_m));
  c.nominal_m = static_cast<float>(p.nominal_range_m);
  c.min_m = static_cast<float>(p.min_range_m);
  c.max_m = static_cast<float>(p.max_range_m);
  c.dark_k = static_cast<float>(ds * p.dark_dropout);
  c.specular_k = static_cast<float>(ds * p.specular_dropout);
  c.cos_start = static_cast<float>(std::cos(p.grazing_start_deg * std::numbers::pi / 180.0));
  c.cos_full = static_cast<float>(std::cos(p.grazing_full_deg * std::numbers::pi / 180.0));
  c.inv_grazing = 1.0f / (c.cos_start - c.cos_full);
  c.distortion_scale = static_cast<float>(p.distortion_scale);
  c.synthetic_gain = static_cast<float>(p.distortion_scale * p.synthetic_amplitude_per_m);
  c.last_level = static_cast<std::int32_t>(t.level_mm.size()) - 1;
  c.level_mm = t.level_mm.data();
  c.width = w;
  const auto row_kernel = p.distortion == DistortionModel::kRedwood     ? model_row_redwood
                          : p.distortion == DistortionModel::kSynthetic ? model_row_synthetic
                                                                        : model_row_plain;
  const auto scattered = p.distortion == DistortionModel::kRedwood     ? model_scattered<DistortionModel::kRedwood>
                         : p.distortion == DistortionModel::kSynthetic ? model_scattered<DistortionModel::kSynthetic>
                                                                       : model_scattered<DistortionModel::kNone>;
  // Pixels modelled apart from their row's blocks (an edge artefact moved their depth, or they are
  // past the row's last whole block of eight), in batches of eight.
  std::uint32_t batch_pixel[kLanes];
  int batch_u[kLanes];
  float batch_z[kLanes];
  std::int32_t batch_mm[kLanes];
  int batched = 0;
  const auto flush = [&] {
    if (batched == 0) return;
    scattered(c, view, batch_pixel, batch_u, batch_z, batched, batch_mm);
    for (int l = 0; l < batched; ++l) out.mm[batch_pixel[l]] = static_cast<std::uint16_t>(batch_mm[l]);
    batched = 0;
  };
  const auto add = [&](std::size_t i, int u, float z) {
    batch_pixel[batched] = static_cast<std::uint32_t>(i);
    batch_u[batched] = u;
    batch_z[batched] = z;
    if (++batched == kLanes) flush();
  };
  const auto thr_m = static_cast<float>(p.edge_threshold_m), thr_k = static_cast<float>(p.edge_threshold_k);
  const auto es = static_cast<float>(p.edge_scale);
  const float hole = static_cast<float>(p.edge_hole_probability) * es;
  const float jit = hole + static_cast<float>(p.jitter_probability) * es;
  const float fly = jit + static_cast<float>(p.flying_probability) * es;
  const auto wz = static_cast<std::size_t>(w);
  t.field.assign(wz, 0.0f);  // stays 0 without correlated noise
  t.edge.resize(wz);
  const auto gw = static_cast<std::size_t>(t.grid_w);
  if (smooth) {  // the field's columns first, once per grid row (grid_h rows, not h): then a row is two rows' blend
    t.grid_field.resize(static_cast<std::size_t>(t.grid_h) * wz);
    for (std::size_t j = 0; j < static_cast<std::size_t>(t.grid_h); ++j) {
      const float* g = &t.grid[j * gw];
      float* f = &t.grid_field[j * wz];
      for (std::size_t u = 0; u < wz; ++u) f[u] = t.col_weight[2 * u] * g[t.col_cell[u]] + t.col_weight[2 * u + 1] * g[t.col_cell[u] + 1];
    }
  }
  float* __restrict const field = t.field.data();
  std::uint8_t* const edge = t.edge.data();

  for (int v = 0; v < h; ++v) {
    const std::size_t row = static_cast<std::size_t>(v) * wz;
    if (smooth) {  // the field along this row: its two grid rows' fields blended
      const std::size_t rj = t.row_cell[static_cast<std::size_t>(v)] / gw;
      const float rw0 = t.row_weight[2 * static_cast<std::size_t>(v)], rw1 = t.row_weight[2 * static_cast<std::size_t>(v) + 1];
      const float* __restrict f0 = &t.grid_field[rj * wz];
      const float* __restrict f1 = f0 + wz;
      for (std::size_t u = 0; u < wz; ++u) field[u] = rw0 * f0[u] + rw1 * f1[u];
    }
    c.field = field;
    if (!t.redwood.empty()) c.redwood_bins = &t.redwood_rows[t.redwood_cell[row] / 80u * 5 * wz];  // the row's cell row
    c.pattern = t.pattern.empty() ? nullptr : &t.pattern[row];
    const float* z = &view.z_m[row];
    std::uint16_t* o = &out.mm[row];
    const auto first = static_cast<std::uint32_t>(row + 1);
    row_kernel(c, z, &view.inv_z[row], &view.material[row], &view.cos_incidence[row], &view.lit[row], first, w, o);
    for (int u = w - w % kLanes; u < w; ++u) add(row + static_cast<std::size_t>(u), u, z[u]);
    flush();  // before the edge pass, which may overwrite these
    if (p.edges) {
      // Depth discontinuities: a flagged pixel may take an artefact against the neighbour that differs most.
      const float* up = v > 0 ? z - w : z;
      const float* down = v + 1 < h ? z + w : z;
      flag_edges(up, z, down, w, thr_m, thr_k, edge);
      for (int u = 0; u < w; ++u) {
        std::uint64_t word;  // most of a row is no edge: skip a word of unflagged pixels at a time
        constexpr int kWord = sizeof word;
        if (u + kWord <= w) {
          std::memcpy(&word, edge + u, sizeof word);
          if (word == 0) {
            u += kWord - 1;
            continue;
          }
        }
        if (!edge[u]) continue;
        const float self = z[u];
        const float zn[4] = {u > 0 ? z[u - 1] : self, u + 1 < w ? z[u + 1] : self, up[u], down[u]};
        float z_other = self;
        float worst = 0.0f;
        for (const float n : zn) {
          const float dz = n > 0.0f ? std::abs(n - self) : 1e9f;
          if (dz > worst) {
            worst = dz;
            z_other = n;
          }
        }
        const std::uint32_t h2 = hash32(c.key_edge + (first + static_cast<std::uint32_t>(u)) * 0x9E3779B9U);
        const float r = unit24(h2);
        if (r < hole || (z_other <= 0.0f && r < fly)) {
          o[u] = 0;
          continue;
        }
        if (r >= fly) continue;  // no artefact: the modelled depth stands
        // Jitter to the other surface, or a flying pixel between the two.
        add(row + static_cast<std::size_t>(u), u, r < jit ? z_other : self + unit24(hash32(h2)) * (z_other - self));
      }
    }
    flush();  // the smooth field is this row's
  }
}

}  // namespace copilot::sim
