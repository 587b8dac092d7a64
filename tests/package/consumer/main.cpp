// Uses the installed amcd package: the listing's case spun up to 100 rpm at dt 0.002 s, one
// line per print interval with its GPPP (peak-to-peak axial gap, in) as `amcd simulate --csv`
// prints it.
#include <cstdio>

#include <amcd/model/simulator.hpp>

int main() {
  amcd::SimulationCase c;  // default: the listing's case
  c.run.rpm_final = 100.0;
  c.run.time_step = 0.002;
  const amcd::SimulationResult result = amcd::simulate(c);
  if (result.status != amcd::RunStatus::kCompleted) {
    std::fprintf(stderr, "consumer: the run did not complete\n");
    return 1;
  }
  for (const amcd::IntervalRow& row : result.rows) std::printf("%.16E\n", row.gppp);
  return 0;
}
