#pragma once
// The simulated chair user, a node on the bus (issue 7). Drives towards the
// door the way a person would - steering for a heading with a slow random
// error, slowing to turn, letting go of the joystick now and then - and waits
// short of the wall for the door icon (if none comes, lines up with the door
// and waits again); presses the CoPilot button a reaction time after the
// DISPLAY shows it. Profiles: a joystick user; a head-array
// user (pads held to drive, a tap to start, no proportional input); a user who
// grabs the joystick back a set time into the traversal.

#include <cstdint>
#include <vector>

#include "stack/core/polygon.h"
#include "stack/core/pose.h"
#include "stack/core/rng.h"
#include "stack/io/can_bus.h"
#include "stack/io/chair_protocol.h"
#include "worlds/scenario.h"

namespace copilot::sim {

struct SimulatedUserParams {
  double wait_distance_m{1.6};    // the user stops this far in front of the wall (x) if no icon is shown,
                                  // and turns on the spot to face the door while waiting
  double cruise_joystick{0.55};   // forward deflection while heading right
  double turn_gain{1.5};          // joystick x per radian of heading error
  double give_up_s{8.0};          // waiting this long without an icon, the user gives up
  // Waiting this long without an icon more than line_up_offset_m off the door's normal, the user
  // lines up with the door, as a person would before trying it: drives to the point on its normal
  // wait_distance_m out (for at most line_up_max_s), faces the door and waits again. < 0: never.
  double line_up_after_s{3.0};
  double line_up_offset_m{0.25};
  double line_up_max_s{12.0};
  // Waiting, the user turns on the spot until the door's centre lies within face_rad of dead
  // ahead; still waiting with no icon after line_up_after_s (if >= 0), squarely, within
  // face_squarely_rad, as a person would who sees nothing happen: a 1.6 m door 1.5 m out spans 56
  // deg of the chair's 65 deg view, and 8 deg off its centre one jamb is out of it.
  double face_rad{0.15};
  double face_squarely_rad{0.06};
  int max_presses{5};             // after that many stops the user gives up too
  double tap_s{0.2};              // head array: a tap's press-to-release time
  // Like a person, the user does not drive into someone: the joystick is let go
  // while a pedestrian's centre is within this far ahead of the vehicle origin ...
  double yield_ahead_m{1.5};
  double yield_side_m{0.8};       // ... and this far either side of the chair's centreline
  // Nor into furniture or a door leaf it can see: while the chair, driven on straight for up to
  // this far, would touch one, the user slows and turns away from it (towards the opening if it
  // stands dead ahead). Where the heading it would like, towards the opening, is clear, it turns
  // that way instead (pass_on_opening_side): a leaf swung towards it whose end is in the way is
  // passed on the door's side, not walked round to the far side, where it hides the door.
  double avoid_ahead_m{0.6};
  bool pass_on_opening_side{true};
  // Like a person, a joystick user whose chair is stuck backs straight off and tries again: when
  // the aid has stopped twice in a row with the path blocked, or when, waiting with no icon, the
  // user would line up with the door but the way there is not clear (then it lines up from where
  // it backed off to). It backs
  // off up to back_off_m (for at most back_off_max_s), only while the footprint a step further
  // back stays clear of what it sees and nobody stands behind; at most max_back_offs times an
  // episode. Head-array users do not (no proportional reverse). 0: never.
  int max_back_offs{2};
  double back_off_m{0.4};
  double back_off_max_s{4.0};
  double back_off_joystick{0.4};  // backward deflection
};

class SimulatedUser {
 public:
  // target_y_m: the lateral position of the opening the user heads for (world).
  SimulatedUser(const worlds::Scenario& s, double target_y_m, const SimulatedUserParams& params = {});

  // One bus period: reads DISPLAY frames, sends JOYSTICK (joystick profiles,
  // every period) and INPUT_EVENT edges. pose: where the chair really is;
  // pedestrians: where the people around it stand (world), which the user sees.
  void on_bus_tick(double t_s, const Transform2<frame::World, frame::Vehicle>& pose, bus::CanBus& bus,
                   const std::vector<Eigen::Vector2d>& pedestrians = {});

  // What the user sees and steers round while driving (world footprints of furniture and door
  // leaves), and the chair's footprint (vehicle frame). None set: the user steers round nothing.
  // structure_world: the walls and the door's frame, which the user does not steer round (it aims
  // at the opening) but never turns on the spot or backs into.
  void set_obstacles(std::vector<Polygon2> obstacles_world, const Polygon2& chair_footprint,
                     std::vector<Polygon2> structure_world = {});

  const bus::Display& display() const { return display_; }
  bool gave_up() const { return gave_up_; }
  bool overrode() const { return overrode_; }
  int presses() const { return presses_; }
  double first_icon_s() const { return first_icon_s_; }  // < 0 if never shown
  bool lined_up() const { return line_up_since_s_ >= 0.0; }  // it drove to line up with the door
  double first_press_s() const { return first_press_s_; }
  int back_offs() const { return back_offs_; }  // times the stuck chair was backed off

 private:
  void send_input(bus::CanBus& bus, bus::InputId id, bool pressed);
  bool someone_ahead(const Transform2<frame::World, frame::Vehicle>& pose, const std::vector<Eigen::Vector2d>& pedestrians) const;
  // Whether a pedestrian stands behind the chair (mirrored someone_ahead).
  bool someone_behind(const Transform2<frame::World, frame::Vehicle>& pose, const std::vector<Eigen::Vector2d>& pedestrians) const;
  // Starts backing off (false if the user may not: head array, none left, or no room behind).
  // A press of the button (or a tap's release) counted at t_s.
  void count_press(double t_s);
  bool start_back_off(double t_s, const Transform2<frame::World, frame::Vehicle>& pose,
                      const std::vector<Eigen::Vector2d>& pedestrians, bool then_line_up);
  // Whether one more step straight back from pose is clear of what the user sees, walls included.
  bool room_behind(const Transform2<frame::World, frame::Vehicle>& pose, const std::vector<Eigen::Vector2d>& pedestrians) const;
  // 0 if driving on straight along yaw_rad is clear; else +1 / -1: the obstacle ahead is to the
  // left / right of the chair.
  int obstacle_along(const Transform2<frame::World, frame::Vehicle>& pose, double yaw_rad) const;
  // Whether the chair can turn on the spot to face `to` (world) and drive straight there without
  // touching an obstacle it sees.
  bool way_clear(const Transform2<frame::World, frame::Vehicle>& pose, const Eigen::Vector2d& to) const;
  // Whether the chair's footprint at (x, y, yaw) (world) touches an obstacle it sees.
  bool touches(double x, double y, double yaw_rad) const;
  // Whether the chair's footprint at (x, y, yaw) touches an obstacle, a wall or the door's frame.
  bool touches_anything(double x, double y, double yaw_rad) const;
  // Whether the chair's footprint, turned on the spot by dyaw, touches an obstacle, a wall or the frame.
  bool turn_touches(const Transform2<frame::World, frame::Vehicle>& pose, double dyaw) const;
  std::vector<Polygon2> obstacles_;
  std::vector<Polygon2> structure_;
  Polygon2 chair_footprint_;

  worlds::UserParams user_;
  SimulatedUserParams p_;
  double target_y_m_;
  Rng rng_;
  bus::FrameEncoder tx_;
  bus::FrameReceiver rx_;
  bus::Display display_{};
  // Whether the display has answered the user's last press (shown TRAVERSING since), and then
  // shown the path blocked: the stop's display shown before the press, or repeated while the
  // press goes round the bus, is not the press's answer.
  bool answered_since_press_{false};
  bool blocked_since_press_{false};
  double heading_offset_rad_{0.0};
  double hesitate_until_s_{-1.0};
  double icon_since_s_{-1.0};
  double waiting_since_s_{-1.0};
  double line_up_since_s_{-1.0};  // when it set off to line up (< 0: it has not)
  bool lining_up_{false};
  bool line_up_considered_{false};
  double traverse_since_s_{-1.0};
  double tap_release_s_{-1.0};
  double first_icon_s_{-1.0}, first_press_s_{-1.0};
  int presses_{0};
  int back_offs_{0};
  int presses_at_back_off_{0};          // presses_ when the last back-off ended
  bool backing_off_{false};
  bool line_up_after_back_off_{false};  // it backed off because the way to line up was not clear
  double back_off_since_s_{-1.0};
  Eigen::Vector2d back_off_from_{Eigen::Vector2d::Zero()};
  bool gave_up_{false}, overrode_{false};
  bool pads_[3]{false, false, false};  // back, left, right as sent
  bus::ControlState last_state_{bus::ControlState::kManual};
};

}  // namespace copilot::sim
