#include "coop_explore/navigator/navigator_options.h"

#include <cmath>

namespace coop_explore {

std::vector<std::string> NavigatorOptions::Validate() const {
  std::vector<std::string> p;
  if (!(control_rate_hz > 0.0 && control_rate_hz <= 100.0)) p.push_back("control_rate_hz must be in (0, 100]");
  if (!(state_rate_hz > 0.0 && state_rate_hz <= 100.0)) p.push_back("state_rate_hz must be in (0, 100]");
  if (!(exploration_period_s > 0.0)) p.push_back("exploration_period_s must be > 0");
  if (!(team_state_timeout_s > 0.0)) p.push_back("team_state_timeout_s must be > 0");
  if (!(teammate_body_radius_m >= 0.0 && teammate_body_radius_m <= 2.0))
    p.push_back("teammate_body_radius_m must be in [0, 2]");
  if (!(stationary_teammate_s >= 0.0) || !std::isfinite(stationary_teammate_s))
    p.push_back("stationary_teammate_s must be >= 0");
  if (!(pose_timeout_s > 0.0)) p.push_back("pose_timeout_s must be > 0");
  if (map_frame.empty() || map_frame[0] == '/') p.push_back("map_frame must be non-empty without a leading '/'");
  if (!base_frame.empty() && base_frame[0] == '/') p.push_back("base_frame must not start with '/'");
  if (strategy.empty()) p.push_back("strategy must not be empty");
  for (const std::string& s : costmap.Validate()) p.push_back("costmap: " + s);
  for (const std::string& s : navigation.Validate()) p.push_back(s);
  return p;
}

}  // namespace coop_explore
