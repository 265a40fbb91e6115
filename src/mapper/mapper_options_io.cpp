#include "coop_explore/mapper/mapper_options_io.h"

#include <cmath>

#include <yaml-cpp/yaml.h>

namespace coop_explore {
namespace mapper {

std::vector<std::string> MapperNodeOptions::Validate() const {
  std::vector<std::string> p;
  auto positive = [&p](double v, const char* name) {
    if (!(v > 0.0)) p.push_back(std::string(name) + " must be > 0");
  };
  positive(map_publish_period_s, "map_publish_period_s");
  positive(tf_publish_period_s, "tf_publish_period_s");
  positive(status_period_s, "status_period_s");
  positive(graph_publish_period_s, "graph_publish_period_s");
  positive(max_scan_age_s, "max_scan_age_s");
  positive(max_scan_future_s, "max_scan_future_s");
  positive(clock_jump_back_s, "clock_jump_back_s");
  if (!(tf_timeout_s >= 0.0)) p.push_back("tf_timeout_s must be >= 0");
  return p;
}

namespace {

struct Ref {
  const char* name;
  double* real = nullptr;
  int* integer = nullptr;
  bool* flag = nullptr;  // written 0 / 1
};

std::vector<Ref> Table(MapperOptions* o, MapperNodeOptions* n) {
  return {
      {"min_travel_distance_m", &o->keyframes.min_travel_distance_m},
      {"min_travel_heading_rad", &o->keyframes.min_travel_heading_rad},
      {"resolution_m", &o->grid.resolution_m},
      {"occupied_ratio", &o->grid.occupied_ratio},
      {"max_free_range_m", &o->grid.max_free_range_m},
      {"grow_margin_m", &o->grid.grow_margin_m},
      {"max_extent_m", &o->grid.max_extent_m},
      {"footprint_free_radius_m", &o->grid.footprint_free_radius_m},
      {"matcher_field_resolution_m", &o->matcher.field_resolution_m},
      {"matcher_field_max_distance_m", &o->matcher.field_max_distance_m},
      {"matcher_score_sigma_m", &o->matcher.score_sigma_m},
      {"matcher_coarse_cells", nullptr, &o->matcher.coarse_cells},
      {"matcher_max_angular_step_rad", &o->matcher.max_angular_step_rad},
      {"matcher_min_angular_step_rad", &o->matcher.min_angular_step_rad},
      {"matcher_refine_iterations", nullptr, &o->matcher.refine_iterations},
      {"matcher_point_refine_iterations", nullptr, &o->matcher.point_refine_iterations},
      {"matcher_refine_huber_m", &o->matcher.refine_huber_m},
      {"matcher_degeneracy_min_eigenvalue", &o->matcher.degeneracy_min_eigenvalue},
      {"matcher_min_inliers", nullptr, &o->matcher.min_inliers},
      {"matcher_normal_max_chord_m", &o->matcher.normal_max_chord_m},
      {"graph_max_iterations", nullptr, &o->graph.max_iterations},
      {"graph_loop_closure_loss_scale", &o->graph.loop_closure_loss_scale},
      {"graph_function_tolerance", &o->graph.function_tolerance},
      {"graph_large_graph_free_nodes", nullptr, &o->graph.large_graph_free_nodes},
      {"graph_large_graph_step_tolerance", &o->graph.large_graph_step_tolerance},
      {"local_map_keyframes", nullptr, &o->local_map_keyframes},
      {"local_search_window_m", &o->local_search_window_m},
      {"local_team_keyframes", nullptr, &o->local_team_keyframes},
      {"local_team_keyframes_per_robot", nullptr, &o->local_team_keyframes_per_robot},
      {"local_team_radius_m", &o->local_team_radius_m},
      {"local_search_window_rad", &o->local_search_window_rad},
      {"match_max_range_m", &o->match_max_range_m},
      {"match_seen_side_only", nullptr, nullptr, &o->match_seen_side_only},
      {"match_point_spacing_m", &o->match_point_spacing_m},
      {"min_match_score", &o->min_match_score},
      {"teammate_body_radius_m", &o->teammate_body_radius_m},
      {"teammate_max_speed_mps", &o->teammate_max_speed_mps},
      {"front_end_max_correction_m", &o->front_end_max_correction_m},
      {"front_end_max_correction_rad", &o->front_end_max_correction_rad},
      {"odom_sigma_xy_m", &o->odom_sigma_xy_m},
      {"odom_sigma_xy_per_m", &o->odom_sigma_xy_per_m},
      {"odom_sigma_theta_rad", &o->odom_sigma_theta_rad},
      {"odom_sigma_theta_per_rad", &o->odom_sigma_theta_per_rad},
      {"odom_sigma_theta_per_m", &o->odom_sigma_theta_per_m},
      {"match_sigma_xy_m", &o->match_sigma_xy_m},
      {"match_sigma_theta_rad", &o->match_sigma_theta_rad},
      {"gap_prior_sigma_xy_m", &o->gap_prior_sigma_xy_m},
      {"gap_prior_sigma_theta_rad", &o->gap_prior_sigma_theta_rad},
      {"loop_search_radius_m", &o->loop_search_radius_m},
      {"loop_min_seq_gap", nullptr, &o->loop_min_seq_gap},
      {"loop_max_candidates", nullptr, &o->loop_max_candidates},
      {"loop_local_map_keyframes", nullptr, &o->loop_local_map_keyframes},
      {"loop_search_window_m", &o->loop_search_window_m},
      {"loop_search_window_rad", &o->loop_search_window_rad},
      {"loop_min_score", &o->loop_min_score},
      {"loop_closure_spacing_keyframes", nullptr, &o->loop_closure_spacing_keyframes},
      {"loop_direct_accept_m", &o->loop_direct_accept_m},
      {"loop_direct_accept_rad", &o->loop_direct_accept_rad},
      {"loop_agreement_m", &o->loop_agreement_m},
      {"loop_agreement_rad", &o->loop_agreement_rad},
      {"loop_pending_keyframes", nullptr, &o->loop_pending_keyframes},
      {"optimize_min_keyframes", nullptr, &o->optimize_min_keyframes},
      {"team_prior_max_disagreement_m", &o->team_prior_max_disagreement_m},
      {"team_prior_max_disagreement_rad", &o->team_prior_max_disagreement_rad},
      {"region_radius_m", &o->region_radius_m},
      {"region_max_boundary_chi2", &o->region_max_boundary_chi2},
      {"region_min_keyframes", nullptr, &o->region_min_keyframes},
      {"regrid_tolerance_m", &o->regrid_tolerance_m},
      {"regrid_rebuild_fraction", &o->regrid_rebuild_fraction},
      {"max_invalid_beam_fraction", &o->max_invalid_beam_fraction},
      {"map_publish_period_s", &n->map_publish_period_s},
      {"tf_publish_period_s", &n->tf_publish_period_s},
      {"status_period_s", &n->status_period_s},
      {"graph_publish_period_s", &n->graph_publish_period_s},
      {"max_scan_age_s", &n->max_scan_age_s},
      {"max_scan_future_s", &n->max_scan_future_s},
      {"clock_jump_back_s", &n->clock_jump_back_s},
      {"tf_timeout_s", &n->tf_timeout_s},
  };
}

}  // namespace

std::vector<std::string> SetMapperParameters(const std::map<std::string, double>& values,
                                             MapperOptions* options, MapperNodeOptions* node) {
  std::vector<std::string> problems;
  const std::vector<Ref> table = Table(options, node);
  for (const auto& [name, value] : values) {
    const Ref* ref = nullptr;
    for (const Ref& r : table)
      if (name == r.name) ref = &r;
    if (!ref) {
      problems.push_back("unknown parameter '" + name + "'");
    } else if (ref->real) {
      *ref->real = value;
    } else if (ref->flag) {
      if (value == 0.0 || value == 1.0)
        *ref->flag = value == 1.0;
      else
        problems.push_back("parameter '" + name + "' must be 0 or 1");
    } else if (std::isfinite(value) && value == std::floor(value) && std::abs(value) < 1e9) {
      *ref->integer = static_cast<int>(value);
    } else {
      problems.push_back("parameter '" + name + "' must be an integer");
    }
  }
  return problems;
}

std::vector<std::string> MapperParameterNames() {
  MapperOptions o;
  MapperNodeOptions n;
  std::vector<std::string> names;
  for (const Ref& r : Table(&o, &n)) names.push_back(r.name);
  return names;
}

std::map<std::string, double> GetMapperParameters(const MapperOptions& options,
                                                  const MapperNodeOptions& node) {
  MapperOptions o = options;
  MapperNodeOptions n = node;
  std::map<std::string, double> values;
  for (const Ref& r : Table(&o, &n)) values[r.name] = r.real ? *r.real : r.flag ? (*r.flag ? 1.0 : 0.0) : *r.integer;
  return values;
}

bool LoadParameterFile(const std::string& path, std::map<std::string, double>* values,
                       std::string* error) {
  try {
    const YAML::Node root = YAML::LoadFile(path);
    if (!root.IsMap()) {
      *error = path + ": not a YAML map";
      return false;
    }
    for (const auto& entry : root) {
      const std::string key = entry.first.as<std::string>();
      try {
        (*values)[key] = entry.second.as<double>();
      } catch (const YAML::Exception&) {
        *error = path + ": '" + key + "' is not a number";
        return false;
      }
    }
  } catch (const YAML::Exception& e) {
    *error = path + ": " + e.what();
    return false;
  }
  return true;
}

}  // namespace mapper
}  // namespace coop_explore
