// The renderer and the structured-light model against geometry (Bullet ray
// casts) and against the statistics they claim.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/ray_caster.h"
#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "sim/sensor/structured_light_model.h"
#include "worlds/generator.h"
#include "worlds/world_geometry.h"
#include "tests/support/sim_fixtures.h"

namespace copilot::sim {
namespace {

const ChairModel& chair() { return copilot::testing::test_chair(); }
const SensorMount& left() { return find_sensor(chair(), "left"); }

worlds::Part box(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size,
                 worlds::Material m = worlds::Material::kMatte) {
  return {name, worlds::Part::Shape::kBox, size, Eigen::Isometry3d(Eigen::Translation3d(centre)), m, false};
}

// A floor and a large wall whose near face is `distance_m` ahead of the world origin along +x.
worlds::WorldGeometry wall_world(double distance_m, worlds::Material m = worlds::Material::kMatte) {
  worlds::WorldGeometry g;
  g.parts.push_back(box("floor", {0, 0, -0.05}, {30, 30, 0.1}));
  g.parts.back().is_floor = true;
  g.parts.push_back(box("wall", {distance_m + 0.05, 0, 3.0}, {0.1, 12.0, 6.0}, m));
  return g;
}

// The sensor 1.5 m up at the origin, looking along +x (turned by yaw about the vertical), landscape.
Transform3<frame::World, frame::Sensor> facing_x(double yaw_deg = 0.0) {
  return Transform3<frame::World, frame::Sensor>(rotation_from_rpy(0, 0, yaw_deg * std::numbers::pi / 180.0) *
                                                     rotation_body_optical(),
                                                 Eigen::Vector3d(0, 0, 1.5));
}

StructuredLightParams only(const char* preset) { return structured_light_preset(preset); }

std::vector<DepthImage> capture(const worlds::WorldGeometry& g, const StructuredLightParams& p, int frames,
                                std::uint64_t seed = 1, const SensorMount& mount = left(),
                                const worlds::Scenario& s = worlds::Scenario{}, RendererOptions ro = {}) {
  DepthRenderer renderer(s, g, nullptr, ro);
  SimulatedDepthSensor sensor(renderer, mount, p, seed);
  std::vector<DepthImage> out(static_cast<std::size_t>(frames));
  for (int f = 0; f < frames; ++f) sensor.capture_at(facing_x(), 0.0, static_cast<std::uint64_t>(f), out[static_cast<std::size_t>(f)]);
  return out;
}

double valid_fraction(const DepthImage& d) {
  std::size_t n = 0;
  for (auto v : d.mm) n += v ? 1 : 0;
  return static_cast<double>(n) / static_cast<double>(d.mm.size());
}

TEST(DepthRenderer, IdealDepthAgreesWithBulletRayCasts) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kHard, 21, 3);
  const worlds::WorldGeometry g = worlds::build_world(s);
  DepthRenderer renderer(s, g, nullptr);
  std::printf("renderer: %s\n", renderer.description().c_str());
  SimulatedDepthSensor sensor(renderer, left(), only("ideal"), 1);
  const Transform3<frame::World, frame::Vehicle> T_world_vehicle(
      rotation_from_rpy(0, 0, s.chair.yaw_deg * std::numbers::pi / 180.0), Eigen::Vector3d(s.chair.x_m, s.chair.y_m, 0));
  DepthImage d;
  sensor.capture(T_world_vehicle, 0.0, 0, d);
  const Transform3<frame::World, frame::Sensor> T_world_sensor = T_world_vehicle * left().T_vehicle_sensor;
  const RayCaster rays(g);
  int compared = 0, agree = 0;
  for (int v = 3; v < d.height; v += 16) {
    for (int u = 5; u < d.width; u += 16) {
      const double z = sensor.last_view().z_m[static_cast<std::size_t>(v * d.width + u)];
      if (z <= 0.0) continue;
      const Eigen::Vector3d ray = left().intrinsics.unproject(u, v);  // z = 1
      const Eigen::Vector3d from = T_world_sensor * Eigen::Vector3d::Zero();
      const auto hit = rays.cast(from, T_world_sensor * Eigen::Vector3d(20.0 * ray));
      if (!hit) continue;
      const double z_ray = (T_world_sensor.inverse() * *hit).z();
      ++compared;
      agree += std::abs(z_ray - z) <= 1e-3 ? 1 : 0;
      // The output frame is the same depth in mm.
      EXPECT_NEAR(d.at(u, v), std::round(1000.0 * z), 1.0);
    }
  }
  std::printf("%d of %d sampled pixels within 1 mm of the ray cast\n", agree, compared);
  EXPECT_GE(agree, 500);
  EXPECT_GE(agree, static_cast<int>(0.98 * compared));  // the rest straddle an edge between two pixels' centres
}

TEST(DepthRenderer, PedestriansStandWhereTheSimulationPutsThem) {
  // On its schedule the pedestrian is 8 m off to the side; placed live, it stands 2 m ahead.
  worlds::Scenario s;
  worlds::Pedestrian p;
  p.radius_m = 0.25;
  p.path_m = {{2.0, 8.0}, {2.0, 9.0}};
  s.pedestrians.push_back(p);
  const worlds::WorldGeometry g = wall_world(5.0);
  DepthRenderer renderer(s, g, nullptr);
  SimulatedDepthSensor sensor(renderer, left(), only("ideal"), 1);
  const auto centre_mm = [&] {
    DepthImage d;
    sensor.capture_at(facing_x(), 3.0, 0, d);
    return d.at(d.width / 2, d.height / 2);
  };
  EXPECT_NEAR(centre_mm(), 5000, 2);  // the wall
  renderer.set_pedestrian_positions({Eigen::Vector2d(2.0, 0.0)});
  EXPECT_NEAR(centre_mm(), 1750, 2);  // the pedestrian's near side, and set_time no longer moves it
  EXPECT_THROW(renderer.set_pedestrian_positions({}), std::invalid_argument);
}

// The CPU rasteriser against OpenGL (llvmpipe here) on a cluttered scene with a
// pedestrian and the chair's own body in view, projector shadows included. They
// may differ only on pixels a triangle edge passes through.
TEST(DepthRenderer, SoftwareAndEglBackendsRenderTheSameView) {
  worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kHard, 21, 3);
  s.pedestrians.push_back(worlds::Pedestrian{});  // placed below, 1.2 m ahead: its projector shadow falls on what is behind
  const worlds::WorldGeometry g = worlds::build_world(s);
  RendererOptions soft_options, egl_options;
  soft_options.backend = RenderBackendKind::kSoftware;
  egl_options.backend = RenderBackendKind::kEgl;
  DepthRenderer soft(s, g, &chair(), soft_options);
  DepthRenderer egl(s, g, &chair(), egl_options);
  std::printf("%s against %s\n", soft.description().c_str(), egl.description().c_str());
  const Transform3<frame::World, frame::Vehicle> T_world_vehicle(
      rotation_from_rpy(0, 0, s.chair.yaw_deg * std::numbers::pi / 180.0), Eigen::Vector3d(s.chair.x_m, s.chair.y_m, 0));
  const Transform3<frame::World, frame::Sensor> T = T_world_vehicle * left().T_vehicle_sensor;
  std::vector<Eigen::Vector2d> xy(s.pedestrians.size(), Eigen::Vector2d(100.0, 100.0));
  xy.back() = (T * Eigen::Vector3d(0.2, 0.0, 1.2)).head<2>();
  soft.set_pedestrian_positions(xy);
  egl.set_pedestrian_positions(xy);
  for (auto* r : {&soft, &egl}) r->set_chair_pose(T_world_vehicle);
  for (const double scale : {1.0, 0.5}) {  // VGA, and QVGA as --fast-depth renders
    DepthIntrinsics in = left().intrinsics;
    in.width_px = static_cast<int>(in.width_px * scale);
    in.height_px = static_cast<int>(in.height_px * scale);
    in.fx_px *= scale;
    in.fy_px *= scale;
    in.cx_px = (in.cx_px + 0.5) * scale - 0.5;
    in.cy_px = (in.cy_px + 0.5) * scale - 0.5;
    RenderedView a, b;
    soft.render(T, in, Eigen::Vector3d(0.075, 0, 0), true, a);
    egl.render(T, in, Eigen::Vector3d(0.075, 0, 0), true, b);
    ASSERT_EQ(a.z_m.size(), b.z_m.size());
    const std::size_t n = a.z_m.size();
    std::size_t hit_agree = 0, both = 0, z_agree = 0, material_agree = 0, cos_agree = 0, lit_agree = 0, unlit = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool ha = a.z_m[i] > 0.0f, hb = b.z_m[i] > 0.0f;
      hit_agree += ha == hb;
      if (!(ha && hb)) continue;
      ++both;
      z_agree += std::abs(a.z_m[i] - b.z_m[i]) <= 1e-3f * std::max(1.0f, b.z_m[i]);
      EXPECT_NEAR(a.inv_z[i] * a.z_m[i], 1.0f, 1e-5f);
      material_agree += a.material[i] == b.material[i];
      cos_agree += std::abs(int(a.cos_incidence[i]) - int(b.cos_incidence[i])) <= 2;
      lit_agree += a.lit[i] == b.lit[i];
      unlit += b.lit[i] == 0;
    }
    const auto share = [](std::size_t k, std::size_t of) { return static_cast<double>(k) / static_cast<double>(of); };
    std::printf("scale %.1f: %zu pixels, %.4f hit agree, of %zu hit by both: z %.4f, material %.4f, cos %.4f, lit %.4f "
                "(%zu unlit)\n", scale, n, share(hit_agree, n), both, share(z_agree, both), share(material_agree, both),
                share(cos_agree, both), share(lit_agree, both), unlit);
    EXPECT_GT(share(both, n), 0.5) << "the scene should fill most of the view";
    EXPECT_GT(unlit, n / 500) << "the scene should cast projector shadows";
    EXPECT_GE(share(hit_agree, n), 0.995);
    EXPECT_GE(share(z_agree, both), 0.995);
    EXPECT_GE(share(material_agree, both), 0.995);
    EXPECT_GE(share(cos_agree, both), 0.99);
    EXPECT_GE(share(lit_agree, both), 0.99);
  }
}

TEST(StructuredLight, WallNoiseMatchesTheModelAndSitsOnQuantisationLevels) {
  StructuredLightParams p = only("carmine-1.09");
  p.distortion = DistortionModel::kNone;
  p.base_dropout = 0.0;
  const int frames = 24;
  const double fb = left().intrinsics.fx_px * p.projector_baseline_m;
  for (double z : {0.5, 1.0, 1.5, 2.0, 2.5, 3.0}) {
    const auto imgs = capture(wall_world(z), p, frames);
    const StructuredLightSensor model(left().intrinsics, p, 1, "check");
    // Per-pixel standard deviation over frames, in the central 200 x 160 px.
    double sum_var = 0.0;
    int pixels = 0, off_level = 0, values = 0;
    for (int v = 160; v < 320; v += 2) {
      for (int u = 220; u < 420; u += 2) {
        double s1 = 0, s2 = 0;
        int n = 0;
        for (const auto& img : imgs) {
          const std::uint16_t mm = img.at(u, v);
          if (!mm) continue;
          s1 += mm;
          s2 += static_cast<double>(mm) * mm;
          ++n;
          // On a level: mm = round(1000 fb / (k/8)) for an integer k.
          const double k = std::round(8.0 * fb / (mm / 1000.0));
          ++values;
          off_level += std::abs(std::round(1000.0 * fb / (k / 8.0)) - mm) > 0.5 ? 1 : 0;
        }
        if (n < frames / 2) continue;
        sum_var += (s2 - s1 * s1 / n) / (n - 1);
        ++pixels;
      }
    }
    const double measured_m = 1e-3 * std::sqrt(sum_var / pixels);
    const double expected_m = model.sigma_z_m(z);
    // The true wall is z along every ray at 0 deg; the optical-axis depth is z everywhere.
    std::printf("z %.1f m: measured sigma %.2f mm, model %.2f mm (%+.1f %%), level step %.2f mm\n", z, 1e3 * measured_m,
                1e3 * expected_m, 100.0 * (measured_m / expected_m - 1.0), 1e3 * z * z / (8.0 * fb));
    EXPECT_NEAR(measured_m / expected_m, 1.0, 0.10) << "at " << z << " m";
    EXPECT_GT(pixels, 3000);
    EXPECT_EQ(off_level, 0) << "of " << values << " values at " << z << " m";
  }
}

TEST(StructuredLight, BoxShadowFallsOnTheSideAndOfTheWidthTheBaselinePredicts) {
  StructuredLightParams p = only("ideal");
  p.shadows = true;
  worlds::WorldGeometry g = wall_world(2.0);
  // A box whose near face is 1.0 m ahead, centred in view.
  g.parts.push_back(box("box", {1.1, 0.0, 1.5}, {0.2, 0.4, 0.4}));
  const DepthImage d = capture(g, p, 1).front();
  const double fb = left().intrinsics.fx_px * p.projector_baseline_m;
  const double predicted_px = fb * (1.0 / 1.0 - 1.0 / 2.0);
  // Along the centre row: wall, shadow?, box, shadow?, wall.
  const int v = 240;
  int box_l = -1, box_r = -1;
  for (int u = 0; u < d.width; ++u) {
    if (d.at(u, v) > 900 && d.at(u, v) < 1100) {
      if (box_l < 0) box_l = u;
      box_r = u;
    }
  }
  ASSERT_GT(box_l, 0);
  int left_shadow = 0, right_shadow = 0;
  for (int u = box_l - 1; u >= 0 && d.at(u, v) == 0; --u) ++left_shadow;
  for (int u = box_r + 1; u < d.width && d.at(u, v) == 0; ++u) ++right_shadow;
  std::printf("box at u %d..%d; shadow %d px left, %d px right; predicted %.1f px\n", box_l, box_r, left_shadow,
              right_shadow, predicted_px);
  // The projector sits at +x (image right) of the camera: the shadow falls on the left (-u) side.
  EXPECT_NEAR(left_shadow, predicted_px, 2.0);
  EXPECT_EQ(right_shadow, 0);
}

TEST(StructuredLight, NothingReturnsUnderTheMinimumRange) {
  const StructuredLightParams p = only("carmine-1.09");
  EXPECT_EQ(valid_fraction(capture(wall_world(0.30), p, 1).front()), 0.0);
  EXPECT_EQ(valid_fraction(capture(wall_world(0.34), p, 1).front()), 0.0);
  EXPECT_GT(valid_fraction(capture(wall_world(0.40), p, 1).front()), 0.5);
  // And with every edge effect turned up, no pixel of a scene with a near box goes under 0.35 m.
  StructuredLightParams edgy = p;
  edgy.flying_probability = 0.8;
  edgy.jitter_probability = 0.2;
  edgy.edge_hole_probability = 0.0;
  worlds::WorldGeometry g = wall_world(1.0);
  g.parts.push_back(box("near_box", {0.25, 0.0, 1.5}, {0.1, 0.2, 0.2}));
  const auto edgy_frames = capture(g, edgy, 2);  // (a range-for over a temporary's member would dangle)
  for (const auto v : edgy_frames.back().mm) EXPECT_TRUE(v == 0 || v >= 350) << v;
  // Beyond the nominal range the data continue, thinning out (in the wall's middle, away
  // from the distortion model's empty border cells).
  const auto centre_returns = [&](double z) {
    const auto frames = capture(wall_world(z), p, 4);
    int n = 0, total = 0;
    for (const auto& d : frames) {
      for (int v = 140; v < 340; ++v) {
        for (int u = 220; u < 420; ++u) {
          n += d.at(u, v) ? 1 : 0;
          ++total;
        }
      }
    }
    return static_cast<double>(n) / total;
  };
  const double at_1 = centre_returns(1.0);
  const double at_35 = centre_returns(3.5);
  std::printf("returns in the middle: %.3f at 1 m, %.3f at 3.5 m\n", at_1, at_35);
  EXPECT_NEAR(at_1, 1.0 - p.base_dropout, 0.01);
  EXPECT_NEAR(at_35, (1.0 - p.base_dropout) * (1.0 - p.far_dropout * (3.5 - 1.4) / (4.0 - 1.4)), 0.01);
  const DepthImage far = capture(wall_world(4.5), p, 1).front();
  int far_returns = 0;
  for (int v = 0; v < 400; ++v) {  // the wall; the floor shows below row ~400, 3.6-4 m away
    for (int u = 0; u < far.width; ++u) far_returns += far.at(u, v) ? 1 : 0;
  }
  EXPECT_EQ(far_returns, 0);
}

TEST(StructuredLight, DarkAndGlassBehaveAsConfigured) {
  StructuredLightParams p = only("carmine-1.09");
  p.distortion = DistortionModel::kNone;
  const double matte = valid_fraction(capture(wall_world(1.5), p, 1).front());
  const double dark = valid_fraction(capture(wall_world(1.5, worlds::Material::kDark), p, 1).front());
  std::printf("returns at 1.5 m: matte %.3f, dark %.3f\n", matte, dark);
  EXPECT_GT(matte, 0.9);
  EXPECT_NEAR(dark / matte, 1.0 - p.dark_dropout * std::min(1.0, 0.5 + 0.5 * 1.5), 0.03);
  p.materials = false;
  EXPECT_NEAR(valid_fraction(capture(wall_world(1.5, worlds::Material::kDark), p, 1).front()), matte, 0.01);

  // A glass pane at 1.0 m in front of a wall at 2.0 m.
  worlds::WorldGeometry g = wall_world(2.0);
  g.parts.push_back(box("pane", {1.0, 0.0, 1.5}, {0.01, 3.0, 3.0}, worlds::Material::kGlass));
  const StructuredLightParams ideal = only("ideal");
  RendererOptions behind;
  RendererOptions none;
  none.glass_visible = true;
  const DepthImage through = capture(g, ideal, 1, 1, left(), {}, behind).front();
  const DepthImage blocked = capture(g, ideal, 1, 1, left(), {}, none).front();
  EXPECT_NEAR(through.at(320, 240), 2000, 2);  // the wall behind the glass
  EXPECT_EQ(blocked.at(320, 240), 0);          // nothing
}

TEST(StructuredLight, SameSeedSameFrameOtherSeedOrFrameDiffers) {
  const StructuredLightParams p = only("carmine-1.09");
  const auto a = capture(wall_world(2.0), p, 2, 5);
  const auto b = capture(wall_world(2.0), p, 2, 5);
  const auto c = capture(wall_world(2.0), p, 1, 6);
  EXPECT_EQ(a[0].mm, b[0].mm);
  EXPECT_EQ(a[1].mm, b[1].mm);
  EXPECT_NE(a[0].mm, a[1].mm);
  EXPECT_NE(a[0].mm, c[0].mm);
}

TEST(StructuredLight, TwoSerialsDistortDifferentlyAndRedwoodFollowsTheMeasuredModel) {
  StructuredLightParams p = only("ideal");
  p.distortion = DistortionModel::kSynthetic;
  SensorMount unit_a = left();
  SensorMount unit_b = left();
  unit_b.intrinsics.serial = "1206240999";
  const StructuredLightSensor a(unit_a.intrinsics, p, 1, "a");
  const StructuredLightSensor a2(unit_a.intrinsics, p, 7, "other-name");
  const StructuredLightSensor b(unit_b.intrinsics, p, 1, "b");
  double diff = 0.0, spread = 0.0, same = 0.0;
  int n = 0;
  for (int v = 0; v < 480; v += 8) {
    for (int u = 0; u < 640; u += 8) {
      diff += std::abs(a.distortion(u, v, 3.0) - b.distortion(u, v, 3.0));
      spread += std::abs(a.distortion(u, v, 3.0) - 1.0);
      same += std::abs(a.distortion(u, v, 3.0) - a2.distortion(u, v, 3.0));
      ++n;
    }
  }
  EXPECT_GT(diff / n, 0.003);       // two units: different patterns
  EXPECT_EQ(same, 0.0);             // the pattern belongs to the unit's serial, not the scenario seed
  EXPECT_NEAR(spread / n, 0.8 * 0.004 * 3.0, 0.006);  // ~1.2 % RMS at 3 m
  // The distortion changes the frames.
  const auto da = capture(wall_world(2.5), p, 1, 1, unit_a).front();
  const auto db = capture(wall_world(2.5), p, 1, 1, unit_b).front();
  EXPECT_NE(da.mm, db.mm);

  p.distortion = DistortionModel::kRedwood;
  const StructuredLightSensor r(left().intrinsics, p, 1, "r");
  EXPECT_NEAR(r.distortion(320, 240, 1.0), 1.0, 0.01);
  int zeros = 0, cells = 0;
  double dev1 = 0.0, dev3 = 0.0;
  for (int v = 3; v < 480; v += 6) {
    for (int u = 4; u < 640; u += 8) {
      const double m1 = r.distortion(u, v, 1.0);
      ++cells;
      if (m1 == 0.0) {
        ++zeros;
        continue;
      }
      dev1 += std::abs(m1 - 1.0);
      dev3 += std::abs(r.distortion(u, v, 3.0) - 1.0);
    }
  }
  EXPECT_NEAR(static_cast<double>(zeros) / cells, 0.11, 0.03);  // ~11 % of cells have no data (the border)
  EXPECT_GT(dev3, 1.5 * dev1);                                  // it grows with depth
}

TEST(StructuredLight, PresetsAndBadParameters) {
  EXPECT_THROW(structured_light_preset("kinect-v2"), std::invalid_argument);
  const auto ideal = structured_light_preset("ideal");
  EXPECT_FALSE(ideal.noise);
  EXPECT_FALSE(ideal.shadows);
  const auto quad = structured_light_preset("quadratic");
  EXPECT_TRUE(quad.noise);
  EXPECT_FALSE(quad.quantize);
  // The quadratic preset: noise only, sigma_z = k z^2 without quantisation levels.
  const auto imgs = capture(wall_world(2.0), quad, 12);
  double s1 = 0, s2 = 0;
  int n = 0;
  for (const auto& img : imgs) {
    const double x = img.at(320, 240);
    s1 += x;
    s2 += x * x;
    ++n;
  }
  EXPECT_GT(s2 / n - (s1 / n) * (s1 / n), 1.0);  // noisy at 2 m (sigma ~5.7 mm)
}

}  // namespace
}  // namespace copilot::sim
