// The closed loop: the unchanged stack drives the simulated chair. A few doors
// of each profile, the user profiles, determinism, and the two-process parity
// (the `copilot` executable over the bridge gives the same episode).
#include "sim/closed_loop.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <numbers>
#include <tuple>
#include <utility>

#include "sim/calibration_rig.h"
#include "worlds/generator.h"
#include "tests/support/sim_fixtures.h"

namespace copilot::sim {
namespace {

const ChairModel& chair() { return copilot::testing::test_chair(); }

EpisodeParams fast() {
  EpisodeParams p;
  p.sensor.resolution_scale = 0.5;  // half-resolution depth: the same model where the stack samples it
  return p;
}

// As the bench runs: the units calibrated on the simulated rig first (once per test binary).
EpisodeParams calibrated() {
  static const EpisodeParams p = [] {
    EpisodeParams q = fast();
    q.luts = calibrate_simulated_chair(chair(), q.sensor);
    return q;
  }();
  return p;
}

worlds::Scenario doorway(double width_m, double x, double y, double yaw_deg) {
  worlds::Scenario s;
  s.name = "test_door";
  s.seed = 21;
  s.layout = worlds::Layout::kDoorway;
  s.doorway.width_m = width_m;
  s.beyond.type = worlds::Beyond::kRoom;
  s.chair = {x, y, yaw_deg};
  s.user.hesitation_probability = 0.0;
  s.time_limit_s = 40.0;
  return s;
}

TEST(ClosedLoop, ThroughAStraightDoorAndThroughOneApproachedAtAnAngle) {
  for (const auto& s : {doorway(0.90, -2.5, 0.0, 0.0), doorway(0.86, -2.6, 0.8, -35.0)}) {
    const EpisodeResult r = run_episode(s, chair(), fast());
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.chair.y_m << ": " << r.detail;
    EXPECT_EQ(r.contacts, 0);
    EXPECT_TRUE(r.offered);
    EXPECT_GT(r.detection_distance_m, 1.0);
    EXPECT_GT(r.min_clearance_m, 0.0);
    EXPECT_LT(r.min_clearance_m, 0.5 * (s.clear_width_m() - 0.61) + 0.02);  // it really went through the opening
    ASSERT_FALSE(r.trajectory.empty());
    EXPECT_GT(r.trajectory.back().x_m, s.wall.thickness_m);
    EXPECT_LT(r.peak_lateral_acc_mps2, 1.0);
  }
}

TEST(ClosedLoop, IntoACorridorTooShallowForTheUsualGoal) {
  // A corridor 1.45 m wide beyond a 0.2 m wall (as paper_00142 of the seed-1 regression): with the
  // goal one chair length (0.99 m) past the sill the chair's front would stand 16 cm from the far
  // wall, inside the costmap's costly band; the goal comes back until the footprint fits, and the
  // chair still ends wholly past the wall.
  worlds::Scenario s = doorway(0.95, -2.5, 0.0, 0.0);
  s.wall.thickness_m = 0.2;
  s.beyond.type = worlds::Beyond::kCorridor;
  s.beyond.depth_m = 1.45;
  const EpisodeResult r = run_episode(s, chair(), fast());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0);
  ASSERT_FALSE(r.trajectory.empty());
  EXPECT_GT(r.trajectory.back().x_m, s.wall.thickness_m + 0.495);
}

TEST(ClosedLoop, GeneratedDoorsOfEachProfileNeverCollide) {
  int passed = 0;
  for (const auto profile : {worlds::Profile::kPaper, worlds::Profile::kNegatives, worlds::Profile::kHard}) {
    for (int i = 0; i < 2; ++i) {
      const worlds::Scenario s = worlds::generate_scenario(profile, 7, i);
      const EpisodeResult r = run_episode(s, chair(), fast());
      EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
      EXPECT_FALSE(r.pedestrian_contact) << s.name;
      if (!r.passable) {
        EXPECT_FALSE(r.offered) << s.name << ": a door icon for an impassable gap (" << r.clear_width_m << " m)";
        EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << ": " << r.detail;
      }
      passed += r.outcome == Outcome::kSuccess;
    }
  }
  EXPECT_GE(passed, 4) << "most of six generated episodes should succeed";
}

TEST(ClosedLoop, HeadArrayUserTapsAndArrives) {
  worlds::Scenario s = doorway(0.95, -2.4, -0.3, 10.0);
  s.user.profile = worlds::UserProfile::kHeadArray;
  const EpisodeResult r = run_episode(s, chair(), fast());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0);
}

TEST(ClosedLoop, AUserWhoStealsControlBackEndsTheTraversal) {
  worlds::Scenario s = doorway(0.95, -2.5, 0.0, 0.0);
  s.user.profile = worlds::UserProfile::kOverride;
  s.user.override_after_s = 1.0;
  const EpisodeResult r = run_episode(s, chair(), fast());
  EXPECT_EQ(r.outcome, Outcome::kAbortedByUser) << r.detail;
  EXPECT_EQ(r.contacts, 0);
}

TEST(ClosedLoop, ABlockedOpeningStopsTheChairWithoutContact) {
  worlds::Scenario s = doorway(0.95, -2.5, 0.0, 0.0);
  worlds::Pedestrian p;  // someone standing in the doorway from 3 s on
  p.start_time_s = 0.0;
  p.speed_mps = 1.0;
  p.path_m = {{0.45, -2.0}, {0.45, 0.0}};
  s.pedestrians.push_back(p);
  const EpisodeResult r = run_episode(s, chair(), fast());
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_FALSE(r.pedestrian_contact);
  EXPECT_NE(r.outcome, Outcome::kSuccess) << r.detail;
}

TEST(ClosedLoop, TheUserLetsGoForSomeoneAhead) {
  // Someone strolls ahead of the chair, the way it is going, then turns off to the side, while
  // the user drives up to the door before it is offered. A user who did not look would drive
  // into their back (checked with the yield turned off): pedestrians do not look behind them.
  worlds::Scenario s = doorway(0.95, -5.0, 0.0, 0.0);
  worlds::Pedestrian p;
  p.start_time_s = 0.0;
  p.speed_mps = 0.3;
  p.path_m = {{-4.0, 0.0}, {-3.2, 0.0}, {-3.2, 4.0}};
  s.pedestrians.push_back(p);
  EpisodeParams blind = fast();
  blind.user.yield_ahead_m = 0.0;
  const EpisodeResult hit = run_episode(s, chair(), blind);
  EXPECT_TRUE(hit.pedestrian_contact) << "the crossing should be a real threat: " << hit.detail;
  const EpisodeResult r = run_episode(s, chair(), fast());
  EXPECT_FALSE(r.pedestrian_contact) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
}

// paper_00510 of the 1,000-door run: the user, driving up to the door before pressing, drove
// into the free end of a leaf swung towards the chair; hard_00018: into a table. A person steers
// round what they see (checked with the look-ahead turned off). Then paper_00510 goes through;
// hard_00018 stops in the squeeze between the table's corner and the leaf (the costmap keeps the
// corner it passes in the sensors' blind zone), which is not the user's doing.
TEST(ClosedLoop, TheUserSteersRoundALeafAndATableItSees) {
  for (const auto& [profile, index] : {std::pair{worlds::Profile::kPaper, 510}, std::pair{worlds::Profile::kHard, 18}}) {
    const worlds::Scenario s = worlds::generate_scenario(profile, 1, index);
    EpisodeParams careless = fast();
    careless.user.avoid_ahead_m = 0.0;
    const EpisodeResult hit = run_episode(s, chair(), careless);
    EXPECT_EQ(hit.outcome, Outcome::kCollision) << s.name << " should be a real threat: " << hit.detail;
    const EpisodeResult r = run_episode(s, chair(), fast());
    EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
    EXPECT_NE(r.outcome, Outcome::kCollision) << s.name << ": " << r.detail;
    if (profile == worlds::Profile::kPaper) {
      EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << ": " << r.detail;
    }
  }
}

// With the user's behaviour undone (`without`), no icon came and the user gave up without lining
// up; with it (`with`), the chair goes through untouched. The second episode's result.
EpisodeResult expect_no_icon_without(const worlds::Scenario& s, const EpisodeParams& without, const EpisodeParams& with) {
  const EpisodeResult waited = run_episode(s, chair(), without);
  EXPECT_EQ(waited.outcome, Outcome::kNeverDetected) << waited.detail;
  EXPECT_FALSE(waited.lined_up);
  const EpisodeResult r = run_episode(s, chair(), with);
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  return r;
}

// paper_00881 of the 1,000-door run: where its user waited, 1.6 m out and 25 deg off the door's
// normal, the leaf swung towards the chair hides the left jamb (its face is seen edge-on and
// returns nothing), so no door can be seen and the icon never came. A person would line up with
// the door and try again; the simulated user does so after 3 s, along a way it sees is clear.
TEST(ClosedLoop, ShownNoIconTheUserLinesUpWithTheDoorAndWaitsAgain) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 1, 881);
  EpisodeParams stay = fast();
  stay.user.line_up_after_s = -1.0;
  const EpisodeResult r = expect_no_icon_without(s, stay, fast());
  EXPECT_TRUE(r.lined_up);
  EXPECT_NE(to_json(r).find("\"lined_up\":true"), std::string::npos);
}

// paper_00488 of closed-loop seed 11: a 1.6 m doorway, no door. The user stopped 1.5 m out, 0.23 m
// off its normal (too little to line up) and 8 deg off facing its centre, which it took for facing
// it; the chair's view is 65 deg wide, the door and 15 cm of wall beside each jamb about 64 deg
// from there, and the left jamb's wall lay out of view: no door could be seen, and the user gave
// up. Still shown no icon after 3 s, the user now turns squarely to the door, and is offered it.
TEST(ClosedLoop, ShownNoIconTheUserFacesTheDoorSquarely) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 11, 488);
  EpisodeParams loose = calibrated();
  loose.user.face_squarely_rad = loose.user.face_rad;
  EXPECT_FALSE(expect_no_icon_without(s, loose, calibrated()).lined_up);
}

// The user's approach as it was before it passed a leaf's end on the door's side: where some of the
// tests below were found, it drove up to a leaf swung towards the chair and pressed beside it.
// As these leaf scenes were found: the user turned away from the middle of an obstacle in its way
// (not past its end on the door's side), and the stack knew of a leaf swung out only what it had
// seen (it did not presume its unseen part, presume_leaf, which now keeps the chair off the leaf's
// end in most of them: ALeafSwungOutStillGoesThroughWithItsUnseenPartPresumed).
EpisodeParams as_found(EpisodeParams p) {
  p.user.pass_on_opening_side = false;
  p.stack.presume_leaf = false;
  return p;
}

// paper_00430 of closed-loop seed 13: a 1.6 m door whose leaf, swung towards the chair, reaches
// 1.6 m out from its hinge. Heading left of the door from its start, the user met the leaf's end in
// its way, turned away from the leaf's middle, and drove round to its far side, where it hides the
// door: no icon, and backing off brought it back there. A person steers past the end on the door's
// side; so does the simulated user where the heading it would like is clear.
TEST(ClosedLoop, ALeafInTheWayIsPassedOnTheDoorsSide) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 13, 430);
  const EpisodeResult lost = run_episode(s, chair(), as_found(calibrated()));
  EXPECT_EQ(lost.outcome, Outcome::kNeverDetected) << lost.detail;
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
}

// Two episodes of the 1,000-door run where the simulated user stood stuck until it gave up, and
// a person would back off and try again (checked with back-offs turned off). paper_00410: the
// user drove up behind the free end of a leaf swung towards the chair, and every press stopped at
// once, the path blocked (no arc or turn on the spot clears the leaf's end); the user backs off
// after two such stops. paper_00601: driving to the door, the user ended beside such a leaf,
// which hides the door; shown no icon, it can neither face the door nor line up with it from
// there; it backs off, lines up and is offered the door. (Calibrated units, as the bench runs:
// uncalibrated, the stack is offered a false opening beside paper_00601's leaf.)
TEST(ClosedLoop, AStuckUserBacksOffAndTriesAgain) {
  for (const auto& [index, stuck_outcome, lines_up] :
       {std::tuple{410, Outcome::kStoppedBlocked, false}, std::tuple{601, Outcome::kNeverDetected, true}}) {
    const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 1, index);
    // The user's part, with the stack as it was when these were found: its detours round a leaf
    // (route_guide.h) take paper_00410's chair elsewhere (and lose it: see bench/RESULTS.md). And
    // the user's approach as it was then: passing a leaf's end on the door's side, paper_00601's
    // user no longer ends up beside it.
    EpisodeParams user = as_found(calibrated());
    user.stack.route.enabled = false;
    EpisodeParams stay = user;
    stay.user.max_back_offs = 0;
    const EpisodeResult stuck = run_episode(s, chair(), stay);
    EXPECT_EQ(stuck.outcome, stuck_outcome) << s.name << ": " << stuck.detail;
    EXPECT_EQ(stuck.backed_off, 0) << s.name;
    EXPECT_FALSE(stuck.lined_up) << s.name;
    const EpisodeResult r = run_episode(s, chair(), user);
    EXPECT_EQ(r.backed_off, 1) << s.name;
    EXPECT_EQ(r.lined_up, lines_up) << s.name;
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << ": " << r.detail;
    EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
    EXPECT_NE(to_json(r).find("\"backed_off\":1"), std::string::npos) << s.name;
  }
}

// A user who presses once: stopped, it does not press again or back off.
EpisodeParams one_press() {
  EpisodeParams p = calibrated();
  p.user.max_presses = 1;
  return p;
}

// paper scenario `index` of `seed`: stopped_blocked with `without` applied to the episode's
// parameters (the stack's or the user's), and through, untouched and with clearance, without it
// (that episode returned); both from `base`.
template <typename Without>
EpisodeResult expect_stopped_without_and_through_with(std::uint64_t seed, int index, Without without,
                                                      const EpisodeParams& base = calibrated()) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, seed, index);
  EpisodeParams off = base;
  without(off);
  const EpisodeResult stuck = run_episode(s, chair(), off);
  EXPECT_EQ(stuck.outcome, Outcome::kStoppedBlocked) << s.name << ": " << stuck.detail;
  const EpisodeResult r = run_episode(s, chair(), base);
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << ": " << r.detail;
  EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
  EXPECT_GT(r.min_clearance_m, 0.0) << s.name;
  return r;
}

// paper_00860 of seed 1: pressed 0.79 m off the centreline 1.55 m before a 0.84 m opening, the
// chair turned in at 28 deg and stopped with its corner at the jamb (path blocked). Up close the
// tracker has lost the door; the stopped traversal's door is still offered, so the user presses
// again, stops again, backs straight off (under the header over the opening, which it does not
// count as in its way) and presses once more; from there the chair lines up and goes through.
// Without the back-off it stays stopped.
TEST(ClosedLoop, AChairStoppedAtAJambBacksOffAndGoesThrough) {
  const EpisodeResult r = expect_stopped_without_and_through_with(1, 860, [](EpisodeParams& p) { p.user.max_back_offs = 0; });
  EXPECT_EQ(r.backed_off, 1) << r.scenario;
}

// paper_00128 and 00531 of seed 3: a leaf hinged at the jamb on the chair's side, swung towards
// it. The centreline's carrot lies beyond the leaf, and the arcs towards it ran the chair's nose
// to the leaf's end, where it stopped (for good, before a stopped traversal's door was offered
// again). With the leaf on the straight way to the carrot, the planner steers by the route guide
// round its end instead, and the chair goes through at the first press. (A user who presses
// again, or backs off, now gets through without the detour too: one press here.) Since an escape
// from the costmap's margin keeps 6.5 cm off where a leaf's end was seen (escape_exact_m),
// paper_00531 stops there at the first press, untouched; the user backs off, presses again, and
// it goes through.
TEST(ClosedLoop, TheChairGoesRoundTheEndOfALeafSwungTowardsIt) {
  for (const int index : {128, 531}) {
    ASSERT_EQ(worlds::generate_scenario(worlds::Profile::kPaper, 3, index).door.type, worlds::DoorType::kHinged) << index;
  }
  expect_stopped_without_and_through_with(3, 128, [](EpisodeParams& p) { p.stack.route.enabled = false; },
                                          as_found(one_press()));
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 3, 531);
  EpisodeParams no_route = as_found(one_press());
  no_route.stack.route.enabled = false;
  EXPECT_EQ(run_episode(s, chair(), no_route).outcome, Outcome::kStoppedBlocked);
  const EpisodeResult first = run_episode(s, chair(), as_found(one_press()));
  EXPECT_EQ(first.outcome, Outcome::kStoppedBlocked) << first.detail;
  EXPECT_EQ(first.contacts, 0) << first.detail;
  const EpisodeResult r = run_episode(s, chair(), as_found(calibrated()));
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_EQ(r.backed_off, 1) << r.detail;
}

// paper_00438 of seed 3: at 0.3-0.4 m/s, the chair's side a few centimetres from a leaf's end
// (going round it), every arc of the dynamic window held for the horizon ran into it: no
// trajectory, a stop, and from standstill no arc either (at the one press here; pressed again,
// it now goes through without the fallback too). Braking as it turns (brake_fallback), the
// chair curves clear of it and goes through. (paper_00860 of seed 1, turning into a 0.84 m
// opening, was the second case; since its door is measured at the leaf's face, 0.845 m wide and
// centred 2 cm off the frame's centre away from the leaf (it was 0.893 m and centred on the frame),
// it stops with the fallback and goes through without it: bench/RESULTS.md, eighteenth session.)
TEST(ClosedLoop, TheChairBrakesAsItTurnsWhereNoArcAtSpeedIsClear) {
  expect_stopped_without_and_through_with(3, 438, [](EpisodeParams& p) { p.stack.planner.brake_fallback = false; },
                                          as_found(one_press()));
}

// paper_00491 of seed 3: the user pressed 2.5 m from a 1.50 m door with a leaf swung towards the
// chair between them. Going round the leaf's end (a detour), the chair turned so far that the
// jambs left the view, 2.53 m from the door: beyond commit_distance_m 2.5 that ended the
// traversal ("door lost"). Since the leaf's sparse returns are a boundary (the sixteenth
// session), the tracker keeps the door until 1.4-1.5 m, where the detour turns it out of view:
// beyond a commit_distance_m of 1.0 that ends the traversal (with 1.5 it goes through). Kept
// within 3.0 m, the committed door (held in the odometry frame) steers it round the leaf and through.
TEST(ClosedLoop, TheCommittedDoorIsKeptWhileADetourTurnsTheChairAwayFromIt) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 3, 491);
  EpisodeParams near_only = calibrated();
  near_only.stack.commit_distance_m = 1.0;
  const EpisodeResult lost = run_episode(s, chair(), near_only);
  EXPECT_NE(lost.outcome, Outcome::kSuccess) << s.name << ": " << lost.detail;
  EXPECT_NE(lost.detail.find("door lost"), std::string::npos) << lost.detail;
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << ": " << r.detail;
  EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
  EXPECT_GT(r.min_clearance_m, 0.0) << s.name;
}

// hard_00020 and 00032: walls 0.44 and 0.33 m thick, and a leaf leaning over the passage
// beside where G is. The goal used to come back towards the sill for what stood beside the
// footprint there, to 0.79 m past it, where the chair's rear was still inside the wall when the
// stack said DONE (a timeout). Only what stands ahead of the footprint, or touches it, brings G
// back now; both go through.
TEST(ClosedLoop, ALeafBesideTheGoalDoesNotBringItBackIntoAThickWall) {
  for (const int index : {20, 32}) {
    const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kHard, 1, index);
    ASSERT_GT(s.wall.thickness_m, 0.3) << s.name;
    const EpisodeResult r = run_episode(s, chair(), calibrated());
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << ": " << r.detail;
    EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
  }
}

// paper_00229 of seed 3: pressed 0.5 m off the centreline, the chair turned into the door at
// 23 deg, and its right wheel touched the near right casing: the costmap had lost that corner
// (seen edge-on from the right, its cell cleared by the rays through the opening). The committed
// door's jambs are obstacles whatever the costmap kept; it goes through with 7 cm to spare, and
// without backing off (it did back off once while the escape check took the presumed jamb for
// its cell's stale hit).
TEST(ClosedLoop, TheCommittedDoorsJambsAreObstaclesThoughTheCostmapLostOne) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 3, 229);
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_GT(r.min_clearance_m, 0.03) << r.detail;
  EXPECT_EQ(r.backed_off, 0) << r.detail;
}

// paper_00165 of seed 15 (the fresh 1,000-door draw of the twenty-fourth session): a leaf swung
// out, square, from the left jamb of a 1.16 m door. The user drove on at the start's heading, 38 deg
// left, past the leaf's end, and turned to the door there with the chair's nose at the leaf's end,
// which no sensor had seen (beside the chair, under the sensors' minimum range); then pressed, and
// the stack drove the nose into it. The leaf seen near its hinge runs on as far as the door is wide:
// the chair stops, the user backs off, and it goes through.
TEST(ClosedLoop, ALeafSeenSwungOutAtItsHingeRunsOnWhereTheChairCannotSeeIt) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 15, 165);
  ASSERT_EQ(s.door.swing, worlds::Swing::kOut);
  EpisodeParams unseen = calibrated();
  unseen.stack.presume_leaf = false;
  const EpisodeResult hit = run_episode(s, chair(), unseen);
  EXPECT_EQ(hit.outcome, Outcome::kCollision) << hit.detail;  // the scene still shows what it tests
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_GE(r.backed_off, 1) << r.detail;
}

// paper_00185 of seed 11: a 0.88 m door, its leaf swung out at 108 deg from the left jamb. The
// chair, pressed 1.8 m out, turns on the spot and goes round the leaf's end; up close the tracked
// width grew to 1.00 m, and a leaf presumed that long ended 11 cm past the real one, on the chair:
// it stopped, and the user backed off. The leaf is presumed as wide as the door was when first
// offered.
TEST(ClosedLoop, ALeafIsPresumedAsWideAsTheDoorWasWhenOffered) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 11, 185);
  ASSERT_EQ(s.door.swing, worlds::Swing::kOut);
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_EQ(r.backed_off, 0) << r.detail;
}

// The leaf scenes of the tests here, with the stack and the user as they are: the leaf's unseen part presumed
// changes what the chair meets at its end, and each still goes through untouched.
TEST(ClosedLoop, ALeafSwungOutStillGoesThroughWithItsUnseenPartPresumed) {
  for (const auto& [seed, index] : {std::pair{1, 410}, std::pair{1, 601}, std::pair{3, 128}, std::pair{3, 531},
                                    std::pair{3, 438}, std::pair{3, 491}, std::pair{9, 142}}) {
    const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, static_cast<std::uint64_t>(seed), index);
    const EpisodeResult r = run_episode(s, chair(), calibrated());
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << " of seed " << seed << ": " << r.detail;
    EXPECT_EQ(r.contacts, 0) << s.name << " of seed " << seed << ": " << r.detail;
  }
}

// paper_00203 of seed 3 (the held-out 1,000-door run of the ninth session): 1.18 m between a
// chair and a file cabinet standing 0.7-0.9 m in front of the wall, seen as a door from 2.8 m and
// driven into (wrong_opening). Above both the wall shows, farther: furniture, not jambs. The real door
// is 2.6 m to the gap's left.
TEST(ClosedLoop, AGapBetweenFurnitureInFrontOfAWallIsNoDoor) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 3, 203);
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
}

// paper_00477 and 00860 of seed 1 (the tenth session's 1,000-door run): the stack stopped the
// chair in and in front of a narrow doorway (path blocked), and the simulated user, back in
// control, turned on the spot to face the door or steer off the leaf and swung the chair into
// the casing: it checked its turns only against the furniture and leaves, not the walls and the
// frame. It must not touch them.
TEST(ClosedLoop, TheSimulatedUserDoesNotTurnTheChairIntoTheDoorFrame) {
  for (const int index : {477, 860}) {
    const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 1, index);
    const EpisodeResult r = run_episode(s, chair(), calibrated());
    EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
    EXPECT_NE(r.outcome, Outcome::kCollision) << s.name << ": " << r.detail;
  }
}

// paper_00030 and 00169 of seed 2: a door whose leaf, swung towards the chair, is seen at a grazing
// angle and returns only sparse pixels. With a boundary made at 15 % of the band I_D sees (not
// 30 %), the stack measured these doors differently and drove the chair into the leaf, both times
// while traversing (the held-out 1,000-door run of the seventh session). They must not touch it.
TEST(ClosedLoop, TheStackDoesNotDriveIntoALeafSeenAtAGrazingAngle) {
  for (const int index : {30, 169}) {
    const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 2, index);
    const EpisodeResult r = run_episode(s, chair(), fast());
    EXPECT_EQ(r.contacts, 0) << s.name << ": " << r.detail;
    EXPECT_NE(r.outcome, Outcome::kCollision) << s.name << ": " << r.detail;
  }
}

// paper_00142 of seed 9: a leaf swung out past square at the left jamb, the chair starting beside
// it on the wall's side. Going round the leaf's end, the chair came within the margin of it by
// the cells' distances and, escaping, slid on at up to 0.4 m/s with its outline one cell from the
// leaf's end, "no nearer" for 1.2 s, until its left drive wheel touched the end: the leaf's last
// 4.5 cm, seen edge-on, were never hit. Judged also by the exact distance to where the leaf was
// seen (escape_exact_m), the escape keeps off it and the chair goes through.
TEST(ClosedLoop, AnEscapeFromTheMarginKeepsOffWhereALeafsEndWasSeen) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 9, 142);
  EpisodeParams seen_only = calibrated();
  seen_only.stack.presume_leaf = false;  // as found: the leaf's unseen part presumed keeps the chair off its end
  EpisodeParams cells_only = seen_only;
  cells_only.stack.planner.escape_exact_m = 0.0;
  const EpisodeResult touched = run_episode(s, chair(), cells_only);
  EXPECT_EQ(touched.outcome, Outcome::kCollision) << touched.detail;
  const EpisodeResult r = run_episode(s, chair(), seen_only);
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_GT(r.min_clearance_m, 0.0) << r.detail;
}

// negatives_00008 of seed 1: a 0.80 m clear opening whose leaf, swung in to 87 deg at the right
// jamb, is hidden behind that jamb and seen edge on from the chair's approach, so the opening
// measures 0.85 m and is offered (a known miss, bench/RESULTS.md). The episode is a wrong opening
// from the press; it then runs on, so that a collision after it would count: the chair fits
// through the 0.80 m with no contact.
TEST(ClosedLoop, ATraversalForAnImpassableOpeningRunsOnForContact) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kNegatives, 1, 8);
  ASSERT_LT(s.clear_width_m(), 0.82);
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  ASSERT_EQ(r.outcome, Outcome::kWrongOpening) << r.detail;
  EXPECT_NE(r.detail.find("none is passable"), std::string::npos) << r.detail;
  EXPECT_NE(r.detail.find("ran on to"), std::string::npos) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  // It ran past the press (at 3.6 s) to the user's giving up after the traversal.
  EXPECT_GT(r.sim_time_s, 10.0) << r.detail;
  EXPECT_GT(r.path_length_m, 3.0) << r.detail;
}

// The faulted run's paper_00021 of seed 2 and 00035 of seed 5 (10 % depth drops, 5 % CAN drops,
// 50 ms CAN latency): the chair stopped, path blocked; the user pressed again, and the stop's
// display, repeated while the press went round the bus, looked like the answer to it: the user
// backed off the chair the press had just set going. That took control back mid-traversal, which
// leaves nothing to resume, and 0.8 m from the door no icon came back: the user gave up. A
// path-blocked display counts as the press's answer only once the display has shown the
// traversal the press started.
TEST(ClosedLoop, UnderCanLatencyTheUserJudgesAPressByTheDisplayThatAnswersIt) {
  for (const auto& [seed, index] : {std::pair{2, 21}, std::pair{5, 35}}) {
    worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, static_cast<std::uint64_t>(seed), index);
    s.faults.depth_drop_probability = 0.1;
    s.faults.can.drop_probability = 0.05;
    s.faults.can.latency_s = 0.05;
    const EpisodeResult r = run_episode(s, chair(), calibrated());
    EXPECT_EQ(r.outcome, Outcome::kSuccess) << s.name << " of seed " << seed << ": " << r.detail;
    EXPECT_EQ(r.contacts, 0) << s.name << " of seed " << seed << ": " << r.detail;
  }
}

// hard_00093 of seed 5: every press stopped again 10 ms later, path blocked. Judging a press by
// the display a reaction time after it (a first form of the rule above), the user's next press,
// due as the stop's icon came back, raced the judgement: it pressed five times and gave up. A stop shown after the press's traversal is its answer: the user backs off, twice,
// and goes through.
TEST(ClosedLoop, AUserWhosePressesStopAtOnceBacksOffInsteadOfPressingOn) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kHard, 5, 93);
  const EpisodeResult r = run_episode(s, chair(), calibrated());
  EXPECT_EQ(r.outcome, Outcome::kSuccess) << r.detail;
  EXPECT_EQ(r.contacts, 0) << r.detail;
  EXPECT_GE(r.backed_off, 1) << r.detail;
}

TEST(ClosedLoop, SameScenarioSameEpisode) {
  worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 3, 1);
  s.faults.can.drop_probability = 0.05;
  s.faults.depth_drop_probability = 0.1;
  const EpisodeResult a = run_episode(s, chair(), fast());
  const EpisodeResult b = run_episode(s, chair(), fast());
  EXPECT_EQ(a.outcome, b.outcome);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t i = 0; i < a.trajectory.size(); ++i) {
    ASSERT_EQ(a.trajectory[i].x_m, b.trajectory[i].x_m) << i;
    ASSERT_EQ(a.trajectory[i].yaw_rad, b.trajectory[i].yaw_rad) << i;
  }
}

// Both sides run on the same calibrated units: the LUTs the simulated rig makes,
// saved as `copilot-calibrate intrinsic` saves them and given to `copilot --lut`.
TEST(ClosedLoop, TwoProcessModeGivesTheSameEpisodeAsInProcess) {
  const worlds::Scenario s = worlds::generate_scenario(worlds::Profile::kPaper, 7, 0);
  EpisodeParams in_process = fast();
  std::vector<std::string> lut_files;
  for (const auto& lut : calibrate_simulated_chair(chair(), in_process.sensor)) {
    lut_files.push_back(::testing::TempDir() + "/parity_lut_" + std::to_string(lut_files.size()) + ".yml.gz");
    save_depth_lut(*lut, lut_files.back());
    in_process.luts.emplace_back(load_depth_lut(lut_files.back()));
  }
  ASSERT_EQ(lut_files.size(), 2u);
  const EpisodeResult local = run_episode(s, chair(), in_process);

  const std::string socket = ::testing::TempDir() + "/copilot_parity.sock";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string uri = "bridge://" + socket;
    const std::string bin = COPILOT_BINARY_DIR "/stack/app/copilot";
    execl(bin.c_str(), bin.c_str(), "--depth", uri.c_str(), "--depth", uri.c_str(), "--can", uri.c_str(), "--lut",
          lut_files[0].c_str(), "--lut", lut_files[1].c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  EpisodeParams p = fast();  // no LUTs here: the stack is the other process
  p.bridge_socket = socket;
  p.bridge_timeout_s = 20.0;
  const EpisodeResult remote = run_episode(s, chair(), p);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "copilot exit status " << status;

  EXPECT_EQ(remote.outcome, local.outcome) << remote.detail << " vs " << local.detail;
  EXPECT_EQ(remote.detection_distance_m, local.detection_distance_m);
  ASSERT_EQ(remote.trajectory.size(), local.trajectory.size());
  for (std::size_t i = 0; i < local.trajectory.size(); ++i) {
    ASSERT_EQ(remote.trajectory[i].x_m, local.trajectory[i].x_m) << "t " << local.trajectory[i].t_s;
    ASSERT_EQ(remote.trajectory[i].y_m, local.trajectory[i].y_m) << "t " << local.trajectory[i].t_s;
    ASSERT_EQ(remote.trajectory[i].state, local.trajectory[i].state) << "t " << local.trajectory[i].t_s;
  }
}

TEST(ClosedLoop, ALutThatFitsNoSensorIsRefusedBeforeTheEpisode) {
  EpisodeParams p = fast();
  DepthLut small;
  small.serial = "qvga";
  small.width = 320;
  small.height = 240;
  small.a.assign(320 * 240, 0.0f);
  small.b.assign(320 * 240, 0.0f);
  small.c.assign(320 * 240, 1.0f);
  p.luts.emplace_back(small);
  try {
    run_episode(doorway(0.9, -2.0, 0.0, 0.0), chair(), p);
    FAIL() << "a 320x240 LUT for a 640x480 sensor was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("depth LUT of qvga is 320x240, sensor 0 640x480"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace copilot::sim
