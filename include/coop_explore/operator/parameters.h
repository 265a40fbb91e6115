#ifndef COOP_EXPLORE_OPERATOR_PARAMETERS_H_
#define COOP_EXPLORE_OPERATOR_PARAMETERS_H_

#include <map>
#include <string>
#include <vector>

#include "coop_explore/operator/operator.h"

namespace coop_explore {
namespace op {

// What the operator node itself needs beyond the core.
struct OperatorNodeOptions {
  double cmd_timeout_s = 0.5;       // no `cmd` for this long: the request becomes "stop"
  double scan_timeout_s = 0.5;      // no usable scan for this long: brake blind
  double command_latency_s = 0.02;  // from publishing cmd_vel until the base acts on it
  bool publish_markers = false;     // the chosen arc and footprint on `operator_markers`
  bool use_team_states = true;      // teammates from `team_states` (Operator::SetTeammates); off:
                                    // robots packed at the start lock up (issue 4)

  std::vector<std::string> Validate() const;
};

// All parameters of the operator node, as one flat set of names (config/operator.yaml,
// docs/parameters/operator.md, the node's private ROS parameters).
struct OperatorParameters {
  OperatorOptions core;
  OperatorNodeOptions node;

  std::vector<std::string> Validate() const;
};

// The parameter names, in documentation order.
std::vector<std::string> OperatorParameterNames();

// Applies flat name -> value pairs (booleans as 0/1) on top of `params`. Returns every problem:
// unknown names (nothing else reads them), non-integers for integer parameters, non-0/1 for
// booleans. Known names with good values are applied even when others are bad.
std::vector<std::string> ApplyOperatorParameters(const std::map<std::string, double>& values,
                                                 OperatorParameters* params);

// The current value of every parameter by name.
std::map<std::string, double> OperatorParameterValues(const OperatorParameters& params);

}  // namespace op
}  // namespace coop_explore

#endif  // COOP_EXPLORE_OPERATOR_PARAMETERS_H_
