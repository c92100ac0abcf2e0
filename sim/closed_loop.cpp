#include "sim/closed_loop.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <optional>
#include <ostream>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sim/drive_episode.h"
#include "sim/render/depth_renderer.h"
#include "sim/sensor/depth_camera.h"
#include "sim/sim_clock.h"
#include "sim/top_down_view.h"
#include "stack/io/bridge.h"
#include "stack/io/candump_log.h"
#include "stack/io/loopback_bus.h"
#include "worlds/world_geometry.h"

namespace copilot::sim {

const char* name(Outcome o) {
  switch (o) {
    case Outcome::kSuccess: return "success";
    case Outcome::kNeverDetected: return "never_detected";
    case Outcome::kWrongOpening: return "wrong_opening";
    case Outcome::kCollision: return "collision";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kStoppedBlocked: return "stopped_blocked";
    case Outcome::kAbortedByUser: return "aborted_by_user";
    case Outcome::kStackFault: return "stack_fault";
  }
  return "?";
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct PendingFrame {
  double deliver_s{0.0};
  std::size_t sensor{0};
  DepthImage image;
};

// The fused image I_D with the last detected door's jambs drawn.
void write_fused_snapshot(const Copilot& stack, const std::string& path) {
  std::vector<Eigen::Vector2d> jambs;
  if (const auto& det = stack.status().last_detection) jambs = {det->left_m, det->right_m};
  write_fused_image(stack.fused(), jambs, path);
}

// Top-down picture: the world, the driven path, the costmap's occupied cells, the final footprint.
void write_top_down(const worlds::Scenario& s, const worlds::WorldGeometry& g, const ChairModel& chair,
                    const std::vector<EpisodeSample>& traj, const Copilot* stack,
                    const Transform2<frame::World, frame::Odom>& T_world_odom, const EpisodeResult& r,
                    const std::string& path) {
  TopDownView view(TopDownView::region_for(s, g), 120.0);
  view.draw_world(s, g);
  if (stack) {  // the costmap (in-process only: a bridged stack keeps its map to itself)
    const RollingCostmap& map = stack->costmap();
    const double res = map.params().resolution_m;
    for (int iy = 0; iy < map.cells(); ++iy) {
      for (int ix = 0; ix < map.cells(); ++ix) {
        if (map.cell_state(ix, iy) != CellState::kOccupied) continue;
        const Eigen::Vector2d c = map.origin_m() + res * Eigen::Vector2d(ix + 0.5, iy + 0.5);
        const Eigen::Vector2d w = T_world_odom * c;
        view.draw_polygon(Polygon2::rectangle(w - Eigen::Vector2d::Constant(0.5 * res), w + Eigen::Vector2d::Constant(0.5 * res)),
                          {200, 40, 200}, {200, 40, 200}, 0.6);
      }
    }
  }
  std::vector<Eigen::Vector2d> driven;
  for (const auto& p : traj) driven.emplace_back(p.x_m, p.y_m);
  view.draw_path(driven, {20, 120, 220}, 2);
  if (const auto* path_odom = stack && stack->status().path ? &*stack->status().path : nullptr) {
    std::vector<Eigen::Vector2d> planned;
    for (const auto& p : path_odom->points) planned.push_back(T_world_odom * p);
    view.draw_path(planned, {40, 180, 40}, 1);
    view.draw_marker(T_world_odom * path_odom->goal_m, {40, 180, 40}, "G");
  }
  if (!traj.empty()) {
    view.draw_polygon(footprint_at(chair.footprint, traj.back().x_m, traj.back().y_m, traj.back().yaw_rad), {20, 120, 220},
                      {10, 60, 120}, 0.3);
  }
  char cap[256];
  std::snprintf(cap, sizeof cap, "%s: %s, %.1f s, clear width %.2f m", r.scenario.c_str(), name(r.outcome), r.sim_time_s,
                r.clear_width_m);
  view.caption(cap);
  view.write_png(path);
}

}  // namespace

EpisodeResult run_episode(const worlds::Scenario& s, const ChairModel& chair, const EpisodeParams& params) {
  const auto wall_start = Clock::now();
  EpisodeResult r;
  r.scenario = s.name;
  r.seed = s.seed;
  r.clear_width_m = s.clear_width_m();
  r.passable = s.layout == worlds::Layout::kDoorway && r.clear_width_m >= 0.82 && s.beyond.type != worlds::Beyond::kObstruction;
  r.start_x_m = s.chair.x_m;
  r.start_y_m = s.chair.y_m;
  r.start_yaw_deg = s.chair.yaw_deg;
  r.user_profile = worlds::name(s.user.profile);

  const worlds::WorldGeometry g = worlds::build_world(s);
  PhysicsWorld physics(s, g, chair, params.physics);
  RendererOptions ro;
  ro.glass_visible = s.glass_returns == worlds::GlassReturns::kNone;
  DepthRenderer renderer(s, g, &chair, ro);
  std::vector<std::unique_ptr<SimulatedDepthSensor>> sensors;
  for (const auto& m : chair.sensors) sensors.push_back(std::make_unique<SimulatedDepthSensor>(renderer, m, params.sensor, s.seed));

  const bus::LoopbackFaults faults = loopback_faults(s);
  bus::LoopbackHub hub(s.seed);
  auto stack_bus = hub.connect("stack", faults);
  auto motor_bus = hub.connect("motor_controller", faults);
  auto user_bus = hub.connect("input", faults);
  const bool record = !params.record_dir.empty();
  auto listener = record ? hub.connect("listener") : nullptr;
  std::ofstream bus_log;
  std::optional<bus::CandumpWriter> log;
  if (record) {
    std::filesystem::create_directories(params.record_dir);
    bus_log.open(params.record_dir + "/bus.log");
    if (!bus_log) throw std::runtime_error(params.record_dir + "/bus.log: cannot write");
    log.emplace(bus_log, "can0");
  }

  MotorControllerNode controller(*motor_bus, chair.encoder_ticks_per_rev, params.controller);
  // The stack: in this process, or a `copilot` process over the bridge (same frames in, same frames out).
  std::optional<Copilot> local;
  std::optional<bus::BridgeSocket> remote;
  if (params.bridge_socket.empty()) {
    local.emplace(chair, params.stack, params.luts);
  } else {
    remote.emplace(bus::BridgeSocket::serve(params.bridge_socket, params.bridge_timeout_s));
  }
  const Eigen::Vector2d true_centre =
      g.clear_opening.empty() ? Eigen::Vector2d(0.0, 0.0) : Eigen::Vector2d(0.0, g.clear_opening.centroid_m().y());
  SimulatedUser user(s, true_centre.y(), params.user);
  {
    // The user sees the furniture and the door leaves, and steers round them; the walls and the
    // door's frame it handles by aiming at the opening, but it does not turn or back into them.
    // What hangs above the chair with its user (the header over the opening, as high as the
    // stack's obstacle band goes) it passes under: the chair in the doorway can back out.
    std::vector<Polygon2> seen, structure;
    for (const auto& part : g.parts) {
      if (part.is_floor || part.bottom_z_m() >= params.stack.obstacles.max_height_m) continue;
      const bool steered_round = part.name.rfind("door_leaf", 0) == 0 || part.name.rfind("clutter", 0) == 0;
      const Eigen::Vector2d h = 0.5 * part.size_m.head<2>();
      const double radius = part.shape == worlds::Part::Shape::kCylinder ? part.size_m.x() : 0.0;
      std::vector<Eigen::Vector2d> corners;
      for (const double sx : {-1.0, 1.0}) {
        for (const double sy : {-1.0, 1.0}) {
          const Eigen::Vector3d corner = radius > 0.0 ? Eigen::Vector3d(sx * radius, sy * radius, 0.0) : Eigen::Vector3d(sx * h.x(), sy * h.y(), 0.0);
          corners.push_back((part.T_world_part * corner).head<2>());
        }
      }
      (steered_round ? seen : structure).push_back(Polygon2::convex_hull(corners));
    }
    user.set_obstacles(std::move(seen), chair.footprint, std::move(structure));
  }
  // Odometry starts at the identity where the chair starts: odom = world moved to the start pose.
  const Transform2<frame::World, frame::Odom> T_world_odom(s.chair.x_m, s.chair.y_m, s.chair.yaw_deg * std::numbers::pi / 180.0);

  Rng depth_faults = rng_for(s.seed, "faults.depth");
  Rng encoder_faults = rng_for(s.seed, "faults.encoders");
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  const double rad_per_tick = 2.0 * std::numbers::pi / chair.encoder_ticks_per_rev;
  const double slip_gain = 1.0 / std::max(1e-3, 1.0 - s.faults.wheel_slip);

  std::deque<PendingFrame> pending;
  std::vector<DepthImage> delivered(sensors.size());
  std::vector<DepthImage> spare;  // recycled frame buffers: no 600 kB allocation per frame
  std::uint64_t frame_index = 0;
  const AxisBox2 opening = g.clear_opening.empty() ? AxisBox2{} : g.clear_opening.bounds();
  const double far_face = s.has_wall() ? s.wall.thickness_m : 0.0;
  const auto end_tick = static_cast<std::int64_t>(s.time_limit_s * SimClock::kTicksPerSecond + 0.5);
  bool done = false;
  bool ever_traversing = false, ever_done = false;
  double last_progress_s = 0.0;
  Eigen::Vector2d last_xy(s.chair.x_m, s.chair.y_m);
  AidState state = AidState::kManual;
  StopCause reason = StopCause::kNone;
  std::size_t seen_contacts = 0;
  double next_snapshot_s = 0.0;
  int snapshot = 0;

  bool wrong_traversal = false;  // a traversal started for the wrong opening, or for an impassable one
  SimClock clock;
  for (; clock.tick <= end_tick && !done; clock.advance()) {
    const double t = clock.now_s();
    if (clock.physics_due()) {
      const auto t0 = Clock::now();
      physics.set_command(controller.command());
      physics.step();
      r.times.physics_s += seconds(Clock::now() - t0);
      if (physics.contacts().size() > seen_contacts) {
        const Contact& c = physics.contacts()[seen_contacts];
        seen_contacts = physics.contacts().size();
        r.contacts = static_cast<int>(seen_contacts);
        r.pedestrian_contact = r.pedestrian_contact || c.other.rfind("pedestrian", 0) == 0;
        r.outcome = Outcome::kCollision;
        char buf[200];
        std::snprintf(buf, sizeof buf, "%s touched %s at %.2f s (%s)", c.chair_body.c_str(), c.other.c_str(), c.t_s, name(state));
        r.detail = buf;
        done = true;
        break;
      }
    }
    if (clock.sensor_due()) {
      const auto t0 = Clock::now();
      const auto T = physics.chair_pose();
      if (!s.pedestrians.empty()) renderer.set_pedestrian_positions(physics.pedestrian_positions());
      for (std::size_t k = 0; k < sensors.size(); ++k) {
        if (uni(depth_faults) < s.faults.depth_drop_probability) continue;  // lost frame
        PendingFrame f;
        f.deliver_s = t + s.faults.depth_latency_s;
        f.sensor = k;
        if (!spare.empty()) {
          f.image = std::move(spare.back());
          spare.pop_back();
        }
        sensors[k]->capture(T, t, frame_index, f.image);
        pending.push_back(std::move(f));
      }
      ++frame_index;
      r.times.depth_s += seconds(Clock::now() - t0);
    }
    if (!clock.bus_due()) continue;

    const auto t_other = Clock::now();
    hub.advance_to(t);
    const auto pose = physics.chair_pose2();
    user.on_bus_tick(t, pose, *user_bus, physics.pedestrian_positions());
    double la = physics.wheel_angle_rad(Side::kLeft) * slip_gain, ra = physics.wheel_angle_rad(Side::kRight) * slip_gain;
    if (s.faults.encoder_noise_ticks > 0.0) {
      la += s.faults.encoder_noise_ticks * rad_per_tick * gauss(encoder_faults);
      ra += s.faults.encoder_noise_ticks * rad_per_tick * gauss(encoder_faults);
    }
    controller.on_bus_tick(t, la, ra);
    std::vector<bus::TimedFrame> rx;
    while (auto f = stack_bus->receive(0.0)) rx.push_back(*f);
    std::vector<const DepthImage*> ptrs(sensors.size(), nullptr);
    while (!pending.empty() && pending.front().deliver_s <= t + 1e-9) {
      PendingFrame& f = pending.front();
      spare.push_back(std::move(delivered[f.sensor]));
      delivered[f.sensor] = std::move(f.image);
      ptrs[f.sensor] = &delivered[f.sensor];
      pending.pop_front();
    }
    r.times.other_s += seconds(Clock::now() - t_other);

    const auto t_stack = Clock::now();
    std::vector<can_frame> tx;
    bus::BridgeTelemetry st;
    if (local) {
      tx = local->step(t, ptrs, rx);
      st = local->telemetry();
    } else {
      bus::BridgeTick tick;
      tick.t_s = t;
      tick.rx = rx;
      for (std::size_t k = 0; k < ptrs.size(); ++k) {
        if (ptrs[k]) tick.depth.emplace_back(static_cast<std::uint32_t>(k), *ptrs[k]);
      }
      remote->send(tick);
      bus::BridgeReply reply;
      if (!remote->receive(reply)) throw std::runtime_error("bridge://" + params.bridge_socket + ": copilot closed the bridge");
      tx = std::move(reply.tx);
      st = reply.telemetry;
    }
    r.times.stack_s += seconds(Clock::now() - t_stack);
    const auto t_after = Clock::now();
    for (const auto& f : tx) stack_bus->send(f);
    if (listener) {
      while (auto f = listener->receive(0.0)) log->write(f->t_s, f->frame);
    }

    // Bookkeeping and the episode's outcome.
    state = static_cast<AidState>(st.state);
    reason = static_cast<StopCause>(st.reason);
    EpisodeSample sample{t, pose.x(), pose.y(), pose.yaw_rad, physics.forward_speed_mps(), physics.yaw_rate_radps(),
                         static_cast<std::uint8_t>(state), st.door_icon};
    r.peak_lateral_acc_mps2 = std::max(r.peak_lateral_acc_mps2, std::abs(sample.speed_mps * sample.yaw_rate_rps));
    r.path_length_m += (pose.translation_m - last_xy).norm();
    if ((pose.translation_m - last_xy).norm() > 0.0005) last_progress_s = t;
    last_xy = pose.translation_m;
    r.trajectory.push_back(sample);
    if (st.door_icon && !r.offered) {
      r.offered = true;
      r.detection_distance_m = (true_centre - pose.translation_m).norm();
    }
    const Polygon2 fp = footprint_at(chair.footprint, pose.x(), pose.y(), pose.yaw_rad);
    if (s.has_wall() && !g.clear_opening.empty()) {
      for (const auto& v : fp.vertices()) {
        if (v.x() >= 0.0 && v.x() <= far_face) {
          const double c = std::min(opening.max_m.y() - v.y(), v.y() - opening.min_m.y());
          r.min_clearance_m = r.min_clearance_m < 0.0 ? c : std::min(r.min_clearance_m, c);
        }
      }
    }
    if (state == AidState::kTraversing && !ever_traversing) {
      ever_traversing = true;
      if (st.has_path) {
        const Eigen::Vector2d c_world = T_world_odom * Eigen::Vector2d(st.door_x_odom_m, st.door_y_odom_m);
        r.door_x_m = c_world.x();
        r.door_y_m = c_world.y();
        r.door_width_m = st.door_width_m;
        if (!r.passable || (c_world - true_centre).norm() > params.match_m) {
          r.outcome = Outcome::kWrongOpening;
          char buf[160];
          std::snprintf(buf, sizeof buf, "traversal started for an opening at (%.2f, %.2f), the door is at (%.2f, %.2f)%s",
                        c_world.x(), c_world.y(), true_centre.x(), true_centre.y(), r.passable ? "" : " (none is passable)");
          r.detail = buf;
          // Run on: whether the chair then touches anything (a collision outranks this) is what
          // the user would feel. Nothing after it can make the episode a success.
          wrong_traversal = true;
        }
      }
    }
    if (!r.passable && r.offered && !done && !wrong_traversal) {
      r.outcome = Outcome::kWrongOpening;
      r.detail = "the door icon was offered for an impassable gap";
      // Run on: a press would show whether the chair then drives into it (a collision outranks this).
    }
    if (state == AidState::kDone && !ever_done) {
      ever_done = true;
      r.time_to_traverse_s = t - user.first_press_s();
    }
    if (wrong_traversal) {
      // Judged at the press; the episode runs on for contact only, to the user giving up or the time limit.
      if (user.gave_up()) done = true;
    } else {
      if (state == AidState::kDone || (ever_done && state == AidState::kManual)) {
        bool past = s.has_wall();
        for (const auto& v : fp.vertices()) past = past && v.x() > far_face;
        if (past && r.passable && physics.forward_speed_mps() < 0.05) {
          r.outcome = Outcome::kSuccess;
          r.detail = "through the door";
          done = true;
        } else if (!past && ever_done && std::abs(physics.forward_speed_mps()) < 0.02) {
          r.outcome = Outcome::kTimeout;
          r.detail = "the stack said DONE before the footprint was past the far face";
          done = true;
        }
      }
      if (user.overrode() && state == AidState::kManual && reason == StopCause::kUserOverride) {
        r.outcome = Outcome::kAbortedByUser;
        r.detail = "the user took control back";
        done = true;
      }
      if (user.gave_up() && !done) {
        if (r.passable) {
          r.outcome = r.offered ? (reason == StopCause::kPathBlocked ? Outcome::kStoppedBlocked
                                   : reason == StopCause::kFault || reason == StopCause::kSensorsStale ||
                                           reason == StopCause::kEncodersStale
                                       ? Outcome::kStackFault
                                       : Outcome::kTimeout)
                                : Outcome::kNeverDetected;
          r.detail = r.offered ? std::string("the user gave up: ") + name(state) + ", " + name(reason)
                               : "the user waited in front of the door; no icon";
        } else if (!r.offered) {
          r.outcome = Outcome::kSuccess;
          r.detail = "never offered";
        }
        done = true;
      }
      if (!done && ever_traversing && state == AidState::kStopped && t - last_progress_s > 10.0) {
        r.outcome = reason == StopCause::kPathBlocked ? Outcome::kStoppedBlocked : Outcome::kStackFault;
        r.detail = std::string("stopped for 10 s: ") + name(reason);
        done = true;
      }
    }
    if (record && local && t >= next_snapshot_s && st.frames_fused > 0) {
      char file[64];
      std::snprintf(file, sizeof file, "/fused_%03d.png", snapshot++);
      write_fused_snapshot(*local, params.record_dir + file);
      next_snapshot_s = t + 1.0;
    }
    r.times.other_s += seconds(Clock::now() - t_after);
  }
  if (remote) {
    bus::BridgeTick bye;
    bye.t_s = clock.now_s();
    bye.done = true;
    remote->send(bye);
  }
  r.sim_time_s = clock.now_s();
  if (wrong_traversal && r.outcome == Outcome::kWrongOpening) {
    r.detail += std::string("; ran on to ") + (user.gave_up() ? "the user giving up" : "the time limit") +
                " without contact (" + name(state) + ", " + name(reason) + ")";
  }
  if (!done) {
    if (!r.passable && !r.offered) {
      r.outcome = Outcome::kSuccess;
      r.detail = "never offered";
    } else if (r.passable && !r.offered) {
      r.outcome = Outcome::kNeverDetected;
      r.detail = "time limit without an icon";
    } else if (r.outcome != Outcome::kWrongOpening) {
      r.outcome = state == AidState::kStopped && reason == StopCause::kPathBlocked ? Outcome::kStoppedBlocked : Outcome::kTimeout;
      r.detail = std::string("time limit: ") + name(state) + ", " + name(reason);
    }
  }
  r.wall_time_s = seconds(Clock::now() - wall_start);
  r.lined_up = user.lined_up();
  r.backed_off = user.back_offs();
  if (record) {
    std::ofstream csv(params.record_dir + "/trajectory.csv");
    write_trajectory_csv(csv, r.trajectory);
    write_top_down(s, g, chair, r.trajectory, local ? &*local : nullptr, T_world_odom, r, params.record_dir + "/top_down.png");
    std::ofstream(params.record_dir + "/result.json") << to_json(r) << '\n';
    std::ofstream(params.record_dir + "/scenario.yaml") << worlds::to_yaml(s);
  }
  return r;
}

namespace {
std::string json_string(const std::string& s) {
  std::string o = "\"";
  for (const char c : s) {
    if (c == '"' || c == '\\') o += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    o += c;
  }
  return o + "\"";
}
}  // namespace

std::string to_json(const EpisodeResult& r) {
  char buf[2048];
  std::snprintf(buf, sizeof buf,
                "{\"scenario\":%s,\"seed\":%llu,\"passable\":%s,\"clear_width_m\":%.4f,\"start_x_m\":%.3f,\"start_y_m\":%.3f,"
                "\"start_yaw_deg\":%.1f,\"user\":%s,\"outcome\":\"%s\",\"detail\":%s,\"sim_time_s\":%.3f,\"wall_time_s\":%.3f,"
                "\"offered\":%s,\"lined_up\":%s,\"backed_off\":%d,\"detection_distance_m\":%.3f,\"time_to_traverse_s\":%.3f,\"path_length_m\":%.3f,"
                "\"min_clearance_m\":%.4f,\"door_x_m\":%.3f,\"door_y_m\":%.3f,\"door_width_m\":%.3f,\"peak_lateral_acc_mps2\":%.3f,\"contacts\":%d,\"pedestrian_contact\":%s,"
                "\"times\":{\"depth_s\":%.3f,\"stack_s\":%.3f,\"physics_s\":%.3f,\"other_s\":%.3f}}",
                json_string(r.scenario).c_str(), static_cast<unsigned long long>(r.seed), r.passable ? "true" : "false",
                r.clear_width_m, r.start_x_m, r.start_y_m, r.start_yaw_deg, json_string(r.user_profile).c_str(), name(r.outcome),
                json_string(r.detail).c_str(), r.sim_time_s, r.wall_time_s, r.offered ? "true" : "false", r.lined_up ? "true" : "false", r.backed_off, r.detection_distance_m,
                r.time_to_traverse_s, r.path_length_m, r.min_clearance_m, r.door_x_m, r.door_y_m, r.door_width_m, r.peak_lateral_acc_mps2, r.contacts,
                r.pedestrian_contact ? "true" : "false", r.times.depth_s, r.times.stack_s, r.times.physics_s, r.times.other_s);
  return buf;
}

void write_trajectory_csv(std::ostream& out, const std::vector<EpisodeSample>& trajectory) {
  out << "t_s,x_m,y_m,yaw_rad,speed_mps,yaw_rate_rps,state,door_icon\n";
  char line[200];
  for (const auto& p : trajectory) {
    std::snprintf(line, sizeof line, "%.3f,%.5f,%.5f,%.5f,%.4f,%.4f,%d,%d\n", p.t_s, p.x_m, p.y_m, p.yaw_rad, p.speed_mps,
                  p.yaw_rate_rps, p.state, p.door_icon ? 1 : 0);
    out << line;
  }
}

}  // namespace copilot::sim
