// `amcd sweep`: grid and Monte Carlo studies of full nonlinear runs, on threads and (when
// built with MPI) across ranks, streamed to a CSV that --resume completes.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "amcd/model/parameters.hpp"

namespace amcd::apps {

/// A study file: the base case, the varied parameters and the metrics.
struct Study {
  std::string path;
  SimulationCase base;
  bool monte_carlo = false;
  struct Grid {
    std::string name;             // case key (underscores)
    std::vector<double> values;   // file units (inches for lengths)
  };
  std::vector<Grid> grid;         // in file order; case index runs row-major, first slowest
  struct Distribution {
    std::string name;
    bool normal = true;           // else uniform
    double a = 0.0, b = 0.0;      // normal: mean, sd; uniform: low, high
  };
  std::vector<Distribution> distributions;
  long count = 0;                 // Monte Carlo cases
  unsigned long long seed = 1;
  bool linear = false;            // also first unstable rpm per model and the sensitivity peak
  double linear_rpm_step = 50.0;
  std::string out;                // from the file, if given
  long cases() const;
  std::vector<std::string> parameter_names() const;
  /// Parameter values of case i (file units), independent of who computes it.
  std::vector<double> parameters(long i) const;
};

/// Reads a study file; throws InputError naming the file, line and key.
Study read_study(const std::string& path);

std::function<int()> add_sweep_command(CLI::App& app);

}  // namespace amcd::apps
