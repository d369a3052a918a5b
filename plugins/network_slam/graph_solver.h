/// @file graph_solver.h
/// Solving the network of poses for all node poses at once.
#pragma once

#include "pose_graph.h"

#include <memory>
#include <string>

namespace strata::network_slam {

struct SolveStats {
  unsigned iterations = 0;
  double initialChi2 = 0, finalChi2 = 0;
  bool converged = false;
};

class GraphSolver {
 public:
  virtual ~GraphSolver() = default;
  /// Move every node but node 0 (the fixed origin) to the poses that best explain the edges,
  /// starting from the current node poses, in at most `maxIterations` iterations.
  virtual SolveStats solve(PoseGraph& graph, unsigned maxIterations) = 0;
};

enum class SolverKind { LuMilios, MrptSpa };

/// The initializers are the plugin's defaults (network_slam_params.cpp).
struct SolverOptions {
  SolverKind kind = SolverKind::LuMilios;
  unsigned maxIterations = 10;  ///< per solve after a loop closure
  /// Stop when no node moves more than this (m, and rad for the heading) in an iteration.
  double tolerance = 1e-3;
};

/// True when the library was built with MRPT's graph SLAM (libmrpt-graphslam-dev).
bool haveMrptGraphSlam();

/// The solver of `options.kind`. Throws std::invalid_argument for MrptSpa when
/// haveMrptGraphSlam() is false.
std::unique_ptr<GraphSolver> makeSolver(const SolverOptions& options);

}  // namespace strata::network_slam
