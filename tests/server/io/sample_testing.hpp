#pragma once
// A sample and a CSV reader for the tests of the formats built on the sample field table (io, batch,
// live, net).
#include <sstream>
#include <string>
#include <vector>

#include "server/io/sample_fields.hpp"

namespace psplab::testing {

/// A stamped sample whose every field has a value of its own (so a field read from the wrong
/// member shows): vectors 0.001, 0.002, … in member order, rules 4/5/6, saturated joints 1 and 3,
/// at_stop joints 2 and 3, disturbances 2 | 8, robot 2.
inline StampedSample distinct_sample() {
  StampedSample s;
  s.robot = 2;
  s.wall_ns = 123456789012;
  Sample& x = s.sample;
  x.step = 7;
  x.time = 0.007;
  double v = 0;
  for (Vec3* m : {&x.tool_desired, &x.tool_actual, &x.angle_desired, &x.angle_actual, &x.angle_error, &x.rate_error,
                  &x.torque, &x.u_fnn, &x.u_smc, &x.surface})
    for (int i = 0; i < 3; ++i) (*m)(i) = (v += 0.001);
  x.tool_error = 0.5;
  x.rules = {4, 5, 6};
  x.saturated = {true, false, true};
  x.at_stop = {false, true, true};
  x.disturbances = 2 | 8;
  x.loop_time = 1e-3;
  x.compute_time = 1.0 / 3.0;
  return s;
}

/// The cells of one line of a samples CSV (numbers only: no quoting).
inline std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) cells.push_back(cell);
  return cells;
}

}  // namespace psplab::testing
