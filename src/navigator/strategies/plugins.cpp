// The pluginlib exports of the built-in strategies (the strategies' PLUGINLIB_EXPORT_CLASS lines;
// listed in strategy_plugins.xml at the repository root).
#include <pluginlib/class_list_macros.hpp>

#include "coop_explore/navigator/strategies/builtin_strategies.h"

PLUGINLIB_EXPORT_CLASS(coop_explore::NearestFrontierStrategy, coop_explore::ExplorationStrategy)
PLUGINLIB_EXPORT_CLASS(coop_explore::MultiWaveStrategy, coop_explore::ExplorationStrategy)
PLUGINLIB_EXPORT_CLASS(coop_explore::MultiWaveWaitStrategy, coop_explore::ExplorationStrategy)
PLUGINLIB_EXPORT_CLASS(coop_explore::MinPosStrategy, coop_explore::ExplorationStrategy)
PLUGINLIB_EXPORT_CLASS(coop_explore::LocalUtilityStrategy, coop_explore::ExplorationStrategy)
PLUGINLIB_EXPORT_CLASS(coop_explore::GlobalUtilityStrategy, coop_explore::ExplorationStrategy)
