#include "engine/policy/flip_config.h"

#include <cmath>
#include <utility>

#include "common/config_reader.h"
#include "common/config_writer.h"
#include "engine/policy/joint_ranges.h"

namespace set {

namespace {

constexpr double kPi = 3.14159265358979;

FlipGroup load_group(ConfigReader r) {
  FlipGroup g;
  r.read("crouch", g.crouch, -kPi, kPi);
  r.read("tuck", g.tuck, -kPi, kPi);
  r.read("land", g.land, -kPi, kPi);
  const std::vector<double> flat = r.number_list("torque", -100, 100);
  if (flat.size() < 6 || flat.size() % 3 != 0)
    throw ConfigError(r.file() + ": torque: needs at least two knots of (abad, hip, knee), got " +
                      std::to_string(flat.size()) + " numbers");
  for (size_t i = 0; i < flat.size(); i += 3) g.torque.push_back({flat[i], flat[i + 1], flat[i + 2]});
  if (r.has("target") != r.has("gain"))
    r.fail(r.has("target") ? "gain" : "target", "target and gain come together (one per torque knot)");
  if (r.has("target")) {
    const size_t knots = g.torque.size();
    const std::vector<double> q = r.number_list("target", -kPi, kPi);
    if (q.size() != 3 * knots)
      r.fail("target", "needs 3 numbers (abad, hip, knee) per torque knot: " + std::to_string(3 * knots) + ", got " +
                           std::to_string(q.size()));
    for (size_t i = 0; i < q.size(); i += 3) g.target.push_back({q[i], q[i + 1], q[i + 2]});
    g.gain = r.number_list("gain", 0.0, 1.0);
    if (g.gain.size() != knots)
      r.fail("gain",
             "needs one number per torque knot: " + std::to_string(knots) + ", got " + std::to_string(g.gain.size()));
  }
  r.finish();
  return g;
}

nlohmann::ordered_json group_json(const FlipGroup& g) {
  nlohmann::ordered_json j;
  j["crouch"] = g.crouch;
  std::vector<double> flat;
  for (const auto& k : g.torque) flat.insert(flat.end(), k.begin(), k.end());
  j["torque"] = flat;
  if (!g.target.empty()) {
    std::vector<double> q;
    for (const auto& k : g.target) q.insert(q.end(), k.begin(), k.end());
    j["target"] = q;
    j["gain"] = g.gain;
  }
  j["tuck"] = g.tuck;
  j["land"] = g.land;
  return j;
}

// The sideflip pushes sideways with the abad joints too; the backflip holds them.
bool tunes_abad(const FlipConfig& c) { return c.axis == 0; }

}  // namespace

FlipConfig load_flip_config(const std::filesystem::path& file) {
  return ConfigReader::load_into<FlipConfig>(file, [](ConfigReader& r, FlipConfig& c) {
    r.read("axis", c.axis, 0, 1);
    c.direction = r.number("direction", -1, 1) < 0 ? -1.0 : 1.0;
    r.read("height_range", c.height_range, 0.2, 1.0);
    r.read("approach_speed", c.approach_speed, 0.0, 2.0);
    r.read("step_time", c.step_time, 0.0, 0.5);
    r.read("crouch_time", c.crouch_time, 0.0, 1.0);
    r.read("push_turn", c.push_turn, 0.0, 3.0);
    r.read("push_time", c.push_time, 0.05, 1.0);
    c.lead = load_group(r.child("lead"));
    c.pivot = load_group(r.child("pivot"));
    if (c.lead.torque.size() != c.pivot.torque.size())
      r.fail("pivot", "pivot.torque needs as many knots as lead.torque");
    if (c.lead.target.empty() != c.pivot.target.empty())
      r.fail("pivot", "lead and pivot both have push targets (target, gain) or neither");
    if (has_push_targets(c)) {
      r.read("push_kp", c.push_kp, 0, 500);
      r.read("push_kd", c.push_kd, 0, 50);
    }
    r.read("open_turn", c.open_turn, 0.0, 7.0);
    r.read("open_lead_time", c.open_lead_time, 0.0, 1.0);
    r.read("pose_kp", c.pose_kp, 0, 500);
    r.read("pose_kd", c.pose_kd, 0, 50);
    r.read("tuck_kp", c.tuck_kp, 0, 500);
    r.read("tuck_kd", c.tuck_kd, 0, 50);
    r.read("land_kp", c.land_kp, 0, 500);
    r.read("land_kd", c.land_kd, 0, 50);
    r.read("touchdown_height", c.touchdown_height, 0.05, 0.6);
    r.read("max_flight_time", c.max_flight_time, 0.1, 3.0);
    r.read("landing_time", c.landing_time, 0.0, 3.0);
  });
}

void save_flip_config(const FlipConfig& c, const std::filesystem::path& file) {
  nlohmann::ordered_json j;
  j["_comment"] = "Running flip plan; tuned by: set-inspector tune --skill " +
                  std::string(c.axis == 1 ? "backflip" : "sideflip") +
                  " (README). Legs: (abad outward +, hip, knee), rad or N·m; lead = legs that rise with the turn.";
  j["axis"] = c.axis;
  j["direction"] = c.direction;
  j["height_range"] = c.height_range;
  j["approach_speed"] = c.approach_speed;
  j["step_time"] = c.step_time;
  j["crouch_time"] = c.crouch_time;
  j["push_turn"] = c.push_turn;
  j["push_time"] = c.push_time;
  if (has_push_targets(c)) {
    j["push_kp"] = c.push_kp;
    j["push_kd"] = c.push_kd;
  }
  j["lead"] = group_json(c.lead);
  j["pivot"] = group_json(c.pivot);
  j["open_turn"] = c.open_turn;
  j["open_lead_time"] = c.open_lead_time;
  j["pose_kp"] = c.pose_kp;
  j["pose_kd"] = c.pose_kd;
  j["tuck_kp"] = c.tuck_kp;
  j["tuck_kd"] = c.tuck_kd;
  j["land_kp"] = c.land_kp;
  j["land_kd"] = c.land_kd;
  j["touchdown_height"] = c.touchdown_height;
  j["max_flight_time"] = c.max_flight_time;
  j["landing_time"] = c.landing_time;
  write_config_file(file, j);
}

bool has_push_targets(const FlipConfig& c) { return !c.lead.target.empty(); }

void check_flip_torques(const FlipConfig& c, double torque_limit, const std::string& file) {
  for (const auto& [name, g] : {std::pair<const char*, const FlipGroup*>{"lead", &c.lead}, {"pivot", &c.pivot}})
    for (size_t k = 0; k < g->torque.size(); ++k)
      for (int j = 0; j < 3; ++j)
        if (std::abs(g->torque[k][j]) > torque_limit)
          throw ConfigError(file + ": " + name + ".torque: knot " + std::to_string(k) + " asks for " +
                            std::to_string(g->torque[k][j]) + " N·m, beyond the robot's torque limit of " +
                            std::to_string(torque_limit) + " N·m");
}

// Layout: crouch_time, push_time, open_turn, then per group (lead, pivot): crouch hip, knee
// (and abad for a sideflip), torque knots (hip, knee, and abad for a sideflip), tuck and land
// hip, knee.
std::vector<double> flip_plan_vector(const FlipConfig& c) {
  std::vector<double> x{c.crouch_time, c.push_time, c.open_turn};
  const int first = tunes_abad(c) ? 0 : 1;
  for (const FlipGroup* g : {&c.lead, &c.pivot}) {
    for (int j = first; j < 3; ++j) x.push_back(g->crouch[j]);
    for (const auto& k : g->torque)
      for (int j = first; j < 3; ++j) x.push_back(k[j]);
    for (int j = 1; j < 3; ++j) x.push_back(g->tuck[j]);
    for (int j = 1; j < 3; ++j) x.push_back(g->land[j]);
  }
  return x;
}

void set_flip_plan_vector(FlipConfig& c, const std::vector<double>& x) {
  size_t i = 0;
  c.crouch_time = x.at(i++);
  c.push_time = x.at(i++);
  c.open_turn = x.at(i++);
  const int first = tunes_abad(c) ? 0 : 1;
  for (FlipGroup* g : {&c.lead, &c.pivot}) {
    for (int j = first; j < 3; ++j) g->crouch[j] = x.at(i++);
    for (auto& k : g->torque)
      for (int j = first; j < 3; ++j) k[j] = x.at(i++);
    for (int j = 1; j < 3; ++j) g->tuck[j] = x.at(i++);
    for (int j = 1; j < 3; ++j) g->land[j] = x.at(i++);
  }
}

std::vector<std::array<double, 2>> flip_plan_bounds(const FlipConfig& c, double torque_limit) {
  // With a push_turn the crouch time is the longest wait for that turn.
  std::vector<std::array<double, 2>> b{{0.1, c.push_turn > 0 ? 1.0 : 0.5}, {0.15, 0.7}, {3.0, 6.2}};
  const int first = tunes_abad(c) ? 0 : 1;
  const JointRanges& pose = kFlipJointRange;
  for (const FlipGroup* g : {&c.lead, &c.pivot}) {
    for (int j = first; j < 3; ++j) b.push_back(pose[j]);
    for (size_t k = 0; k < g->torque.size(); ++k)
      for (int j = first; j < 3; ++j) b.push_back({-torque_limit, torque_limit});
    for (int j = 1; j < 3; ++j) b.push_back(pose[j]);
    for (int j = 1; j < 3; ++j) b.push_back(pose[j]);
  }
  return b;
}

}  // namespace set
