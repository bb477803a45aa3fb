#pragma once
// Records of `stsp robot`: the summary of each robot of a run (distance,
// speed, MSD exponent and transport, weight period, the run's bound checks)
// and the state of every robot at a sample of the time series.
#include <string>
#include <vector>

#include "stsp/model/stsp_network.hpp"
#include "stsp/report/record.hpp"
#include "stsp/robot/summary.hpp"

namespace stsp::report {

// What ran: the set and its network, the paper's mode for it, the world.
struct RobotRunId {
  std::string set;
  StspParameters params;
  std::string paper_mode;  // the preset's ground mode; empty for custom parameters
  std::string environment, actuator;
};

// The paper's transport for its mode names: loops (tori) and circles stay
// bounded, snakes move ballistically, chaos diffuses; "" for other names.
std::string paper_transport(const std::string& mode);
// From the fitted MSD exponent: d² ~ τ² ballistic, τ diffusive, τ⁰ bounded,
// with the thresholds halfway between; "at rest" when the robot hardly moved.
std::string transport(const robot::RunSummary& s);

// Robot `robot` (from 1) of a run that completed.
Record robot_summary_record(const RobotRunId& id, int robot, const robot::RunSummary& s,
                            const robot::RunRecord& run, long solver_messages);
// A run that failed: its status says why.
Record robot_failure_record(const RobotRunId& id, const std::string& why);
// The columns of both, in order.
std::vector<std::string> robot_summary_columns();

// Robot i (from 0) of the world now: time, pose, velocities, the weights'
// positions and targets, the network's state.
Record robot_sample_record(const robot::World& world, int i);
std::vector<std::string> robot_sample_columns();

}  // namespace stsp::report
