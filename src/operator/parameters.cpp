#include "coop_explore/operator/parameters.h"

#include <cmath>
#include <functional>

namespace coop_explore {
namespace op {
namespace {

enum class Kind { kReal, kInteger, kBoolean };

struct Field {
  const char* name;
  Kind kind;
  std::function<double&(OperatorParameters&)> real;  // kReal
  std::function<int&(OperatorParameters&)> integer;   // kInteger
  std::function<bool&(OperatorParameters&)> boolean;  // kBoolean
};

#define COOP_REAL(name, member) \
  Field { name, Kind::kReal, [](OperatorParameters& p) -> double& { return p.member; }, {}, {} }
#define COOP_INT(name, member) \
  Field { name, Kind::kInteger, {}, [](OperatorParameters& p) -> int& { return p.member; }, {} }
#define COOP_BOOL(name, member) \
  Field { name, Kind::kBoolean, {}, {}, [](OperatorParameters& p) -> bool& { return p.member; } }

const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = {
      COOP_REAL("footprint_length_m", core.arcs.footprint.length_m),
      COOP_REAL("footprint_width_m", core.arcs.footprint.width_m),
      COOP_REAL("footprint_center_x_m", core.arcs.footprint.center_x_m),
      COOP_REAL("max_linear_velocity_mps", core.arcs.max_linear_velocity_mps),
      COOP_REAL("max_angular_velocity_rps", core.arcs.max_angular_velocity_rps),
      COOP_REAL("max_linear_acceleration_mps2", core.max_linear_acceleration_mps2),
      COOP_REAL("max_angular_acceleration_rps2", core.max_angular_acceleration_rps2),
      COOP_REAL("local_map_size_m", core.local_map.size_m),
      COOP_REAL("local_map_resolution_m", core.local_map.resolution_m),
      COOP_REAL("local_map_recenter_distance_m", core.local_map.recenter_distance_m),
      COOP_BOOL("local_map_clear_on_no_return", core.local_map.clear_on_no_return),
      COOP_INT("local_map_moving_hold_scans", core.local_map.moving_hold_scans),
      COOP_INT("arc_count", core.arcs.arc_count),
      COOP_REAL("lookahead_distance_m", core.arcs.lookahead_distance_m),
      COOP_REAL("lookahead_angle_rad", core.arcs.lookahead_angle_rad),
      COOP_REAL("table_resolution_m", core.arcs.table_resolution_m),
      COOP_REAL("sample_step_m", core.arcs.sample_step_m),
      COOP_REAL("safety_margin_m", core.safety_margin_m),
      COOP_REAL("selection_margin_m", core.selection_margin_m),
      COOP_REAL("moving_obstacle_margin_m", core.moving_obstacle_margin_m),
      COOP_REAL("moving_obstacle_prediction_s", core.moving_obstacle_prediction_s),
      COOP_REAL("moving_obstacle_min_speed_mps", core.moving_obstacle_min_speed_mps),
      COOP_REAL("moving_obstacle_assumed_speed_mps", core.moving_obstacle_assumed_speed_mps),
      COOP_REAL("moving_cluster_distance_m", core.moving.cluster_distance_m),
      COOP_REAL("moving_min_fraction", core.moving.min_moving_fraction),
      COOP_REAL("moving_gate_distance_m", core.moving.gate_distance_m),
      COOP_REAL("moving_history_s", core.moving.history_s),
      COOP_REAL("moving_min_history_s", core.moving.min_history_s),
      COOP_REAL("moving_max_speed_mps", core.moving.max_speed_mps),
      COOP_REAL("teammate_margin_m", core.teammate_margin_m),
      COOP_REAL("teammate_timeout_s", core.teammates.timeout_s),
      COOP_REAL("teammate_velocity_window_s", core.teammates.velocity_window_s),
      COOP_REAL("teammate_min_velocity_span_s", core.teammates.min_velocity_span_s),
      COOP_REAL("teammate_max_speed_mps", core.teammates.max_speed_mps),
      COOP_REAL("control_period_s", core.control_period_s),
      COOP_REAL("reaction_time_s", core.reaction_time_s),
      COOP_REAL("braking_distance_factor", core.braking_distance_factor),
      COOP_REAL("slow_clearance_m", core.slow_clearance_m),
      COOP_REAL("min_slow_fraction", core.min_slow_fraction),
      COOP_REAL("weight_closeness", core.weight_closeness),
      COOP_REAL("weight_safety", core.weight_safety),
      COOP_REAL("weight_continuity", core.weight_continuity),
      COOP_REAL("weight_keep_right", core.weight_keep_right),
      COOP_REAL("weight_keep_right_oncoming", core.weight_keep_right_oncoming),
      COOP_REAL("stuck_time_s", core.stuck_time_s),
      COOP_REAL("progress_distance_m", core.progress_distance_m),
      COOP_REAL("progress_angle_rad", core.progress_angle_rad),
      COOP_REAL("escape_time_s", core.escape_time_s),
      COOP_REAL("cmd_timeout_s", node.cmd_timeout_s),
      COOP_REAL("scan_timeout_s", node.scan_timeout_s),
      COOP_REAL("command_latency_s", node.command_latency_s),
      COOP_BOOL("publish_markers", node.publish_markers),
      COOP_BOOL("use_team_states", node.use_team_states),
      COOP_BOOL("escape_over_seen_ground_only", core.escape_over_seen_ground_only),
      COOP_BOOL("reverse_over_seen_ground_only", core.reverse_over_seen_ground_only),
  };
  return fields;
}

#undef COOP_REAL
#undef COOP_INT
#undef COOP_BOOL

}  // namespace

std::vector<std::string> OperatorNodeOptions::Validate() const {
  std::vector<std::string> problems;
  if (!(cmd_timeout_s > 0.0)) problems.push_back("cmd_timeout_s must be > 0");
  if (!(scan_timeout_s > 0.0)) problems.push_back("scan_timeout_s must be > 0");
  if (!(command_latency_s >= 0.0 && command_latency_s <= 5.0))
    problems.push_back("command_latency_s must be in [0, 5]");
  return problems;
}

std::vector<std::string> OperatorParameters::Validate() const {
  std::vector<std::string> problems = core.Validate();
  for (const std::string& p : node.Validate()) problems.push_back(p);
  return problems;
}

std::vector<std::string> OperatorParameterNames() {
  std::vector<std::string> names;
  for (const Field& f : Fields()) names.push_back(f.name);
  return names;
}

std::vector<std::string> ApplyOperatorParameters(const std::map<std::string, double>& values,
                                                 OperatorParameters* params) {
  std::vector<std::string> problems;
  for (const auto& [name, value] : values) {
    const Field* field = nullptr;
    for (const Field& f : Fields())
      if (name == f.name) field = &f;
    if (field == nullptr) {
      problems.push_back("unknown parameter '" + name + "' (not read by the operator)");
      continue;
    }
    switch (field->kind) {
      case Kind::kReal:
        field->real(*params) = value;
        break;
      case Kind::kInteger:
        if (!std::isfinite(value) || value != std::round(value) || std::abs(value) > 1e9)
          problems.push_back(name + " must be an integer");
        else
          field->integer(*params) = static_cast<int>(value);
        break;
      case Kind::kBoolean:
        if (value != 0.0 && value != 1.0)
          problems.push_back(name + " must be true or false");
        else
          field->boolean(*params) = value != 0.0;
        break;
    }
  }
  return problems;
}

std::map<std::string, double> OperatorParameterValues(const OperatorParameters& params) {
  OperatorParameters copy = params;
  std::map<std::string, double> values;
  for (const Field& f : Fields()) {
    switch (f.kind) {
      case Kind::kReal: values[f.name] = f.real(copy); break;
      case Kind::kInteger: values[f.name] = f.integer(copy); break;
      case Kind::kBoolean: values[f.name] = f.boolean(copy) ? 1.0 : 0.0; break;
    }
  }
  return values;
}

}  // namespace op
}  // namespace coop_explore
