#include "engine/lab/tuning/flip_plan_space.h"

#include <algorithm>
#include <stdexcept>

#include "engine/policy/joint_ranges.h"

namespace set {

namespace {

int first_joint(const FlipConfig& c) { return c.axis == 0 ? 0 : 1; }  // the sideflip searches abad

void need_targets(const FlipConfig& c) {
  if (!has_push_targets(c)) throw std::invalid_argument("a dense flip plan needs push targets (dense_flip_plan)");
}

// Visits every searched number of the plan in the layout's order with its bounds.
template <class Config, class Visit>
void for_each_value(Config& c, double torque_limit, Visit visit) {
  visit(c.crouch_time, {0.02, 0.4});
  visit(c.push_time, {0.15, 0.6});
  visit(c.open_turn, {3.0, 6.2});
  visit(c.open_lead_time, {0.0, 0.25});
  visit(c.push_kp, {0.0, 120.0});
  visit(c.push_kd, {0.0, 4.0});
  const int first = first_joint(c);
  const JointRanges& pose = kFlipJointRange;
  for (auto* g : {&c.lead, &c.pivot}) {
    for (int j = first; j < 3; ++j) visit(g->crouch[j], pose[j]);
    for (size_t k = 0; k < g->torque.size(); ++k) {
      for (int j = first; j < 3; ++j) visit(g->target[k][j], pose[j]);
      for (int j = first; j < 3; ++j) visit(g->torque[k][j], {-torque_limit, torque_limit});
      visit(g->gain[k], {0.0, 1.0});
    }
    for (int j = first; j < 3; ++j) visit(g->tuck[j], pose[j]);
    for (int j = first; j < 3; ++j) visit(g->land[j], pose[j]);
  }
}

}  // namespace

FlipConfig dense_flip_plan(const FlipConfig& config, int knots) {
  if (knots < 2) throw std::invalid_argument("a dense flip plan needs at least 2 knots");
  if (has_push_targets(config) && static_cast<int>(config.lead.torque.size()) == knots) return config;
  FlipConfig c = config;
  for (auto* g : {&c.lead, &c.pivot}) {
    const std::vector<LegTriple> from = g->torque;
    const bool had_targets = !g->target.empty();
    const std::vector<LegTriple> from_target = g->target;
    const std::vector<double> from_gain = g->gain;
    g->torque.assign(knots, {});
    g->target.assign(knots, g->crouch);
    g->gain.assign(knots, 0.0);
    for (int k = 0; k < knots; ++k) {
      const double u = static_cast<double>(k) / (knots - 1) * static_cast<double>(from.size() - 1);
      const size_t i = std::min(static_cast<size_t>(u), from.size() - 2);
      const double f = u - static_cast<double>(i);
      for (int j = 0; j < 3; ++j) {
        g->torque[k][j] = from[i][j] * (1 - f) + from[i + 1][j] * f;
        if (had_targets) g->target[k][j] = from_target[i][j] * (1 - f) + from_target[i + 1][j] * f;
      }
      if (had_targets) g->gain[k] = from_gain[i] * (1 - f) + from_gain[i + 1] * f;
    }
  }
  if (!has_push_targets(config)) {
    c.push_kp = c.pose_kp;
    c.push_kd = c.pose_kd;
  }
  return c;
}

std::vector<double> dense_plan_vector(const FlipConfig& config) {
  need_targets(config);
  std::vector<double> x;
  FlipConfig c = config;
  for_each_value(c, 1.0, [&](double& v, std::array<double, 2>) { x.push_back(v); });
  return x;
}

void set_dense_plan_vector(FlipConfig& config, const std::vector<double>& x) {
  need_targets(config);
  size_t i = 0;
  for_each_value(config, 1.0, [&](double& v, std::array<double, 2>) { v = x.at(i++); });
  if (i != x.size())
    throw std::invalid_argument("a dense flip plan vector of " + std::to_string(x.size()) + " numbers for a plan of " +
                                std::to_string(i));
}

std::vector<std::array<double, 2>> dense_plan_bounds(const FlipConfig& config, double torque_limit) {
  need_targets(config);
  std::vector<std::array<double, 2>> b;
  FlipConfig c = config;
  for_each_value(c, torque_limit, [&](double&, std::array<double, 2> range) { b.push_back(range); });
  return b;
}

}  // namespace set
