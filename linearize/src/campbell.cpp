#include "amcd/linearize/campbell.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>

#include "amcd/model/interrupt.hpp"

namespace amcd::linearize {

std::vector<double> rpm_grid(const CampbellOptions& o) {
  std::vector<double> grid;
  const double span = o.rpm_max - o.rpm_min;
  const long count = static_cast<long>(std::floor(span / o.rpm_step + 1e-9)) + 1;
  for (long i = 0; i < count; ++i) grid.push_back(o.rpm_min + i * o.rpm_step);
  return grid;
}

namespace {

bool unstable(const SimulationCase& c, ModelKind kind, double rpm) {
  const ModelMatrix m = model_matrix(linearize(c, rpm), kind);
  const double g = growth_of(m, c);
  return m.discrete ? g > 1.0 + kDiscreteTolerance : g > kContinuousTolerance;
}

// First-rpm numbering: by label, then frequency, so ids read in a stable order.
void number(std::vector<Mode>& modes) {
  std::vector<int> order(modes.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    if (modes[a].label != modes[b].label) return modes[a].label < modes[b].label;
    if (modes[a].frequency_hz != modes[b].frequency_hz) return modes[a].frequency_hz < modes[b].frequency_hz;
    return modes[a].s.imag() > modes[b].s.imag();
  });
  for (std::size_t k = 0; k < order.size(); ++k) modes[order[k]].id = static_cast<int>(k);
}

}  // namespace

double refine_boundary(const SimulationCase& c, ModelKind kind, double stable_rpm, double unstable_rpm,
                       double tolerance_rpm) {
  double lo = stable_rpm, hi = unstable_rpm;
  for (int i = 0; i < 200 && hi - lo > tolerance_rpm; ++i) {
    const double mid = 0.5 * (lo + hi);
    (unstable(c, kind, mid) ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

bool IsValid(const CampbellOptions& o, std::string* why) {
  auto fail = [&](const std::string& message) {
    if (why) *why = message;
    return false;
  };
  if (!std::isfinite(o.rpm_min)) return fail("rpm_min must be a finite number of rev/min");
  if (!std::isfinite(o.rpm_max)) return fail("rpm_max must be a finite number of rev/min");
  if (!(o.rpm_max >= o.rpm_min))
    return fail("rpm_max " + std::to_string(o.rpm_max) + " is below rpm_min " + std::to_string(o.rpm_min) +
                ": must be rpm_min <= rpm_max");
  if (!std::isfinite(o.rpm_step)) return fail("rpm_step must be a finite number of rev/min > 0");
  if (!(o.rpm_step > 0.0)) return fail("rpm_step " + std::to_string(o.rpm_step) + " is out of range: must be > 0");
  if ((o.rpm_max - o.rpm_min) / o.rpm_step > 1e7)
    return fail("rpm_step is too fine: more than 10 million points from rpm_min to rpm_max");
  if (o.threads < 0 || o.threads > 1024) return fail("threads must be in 0..1024 (0: all cores)");
  return true;
}

CampbellResult campbell(const SimulationCase& c, const CampbellOptions& o,
                        const std::function<void(const CampbellPoint&)>& on_point) {
  if (std::string why; !IsValid(o, &why)) throw std::invalid_argument(why);
  const auto start = std::chrono::steady_clock::now();
  CampbellResult result;
  result.options = o;
  result.time_step = c.run.time_step;
  result.integrator = c.run.integrator;
  result.substeps = c.run.substeps;
  result.rpms = rpm_grid(o);
  const std::size_t n = result.rpms.size();
  // Validate once on the calling thread so bad input is reported before any work.
  (void)linearize(c, result.rpms.front());

  unsigned threads = o.threads > 0 ? static_cast<unsigned>(o.threads) : std::max(1u, std::thread::hardware_concurrency());
  threads = static_cast<unsigned>(std::min<std::size_t>(threads, n));
  const std::size_t block = std::max<std::size_t>(64, 16 * threads);
  std::vector<CampbellPoint> chunk;
  CampbellPoint previous;
  std::array<bool, 3> found{false, false, false};
  std::array<double, 3> last_stable_rpm{};
  std::array<bool, 3> have_stable{false, false, false};

  for (std::size_t begin = 0; begin < n; begin += block) {
    const std::size_t end = std::min(n, begin + block);
    chunk.assign(end - begin, CampbellPoint{});
    std::atomic<std::size_t> next{begin};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    auto work = [&]() {
      for (std::size_t i; (i = next.fetch_add(1)) < end;) {
        try {
          check_interrupt();
          CampbellPoint& p = chunk[i - begin];
          p.rpm = result.rpms[i];
          const LinearModels m = linearize(c, p.rpm);
          for (int k = 0; k < 3; ++k) p.models[k] = analyse(model_matrix(m, kAllModels[k]), c);
          if (o.transmissibility) p.transmissibility = transmissibility(m, c);
        } catch (...) {
          std::lock_guard<std::mutex> lock(failure_mutex);
          if (!failure) failure = std::current_exception();
        }
      }
    };
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
    work();
    for (auto& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);

    for (std::size_t i = begin; i < end; ++i) {
      CampbellPoint& p = chunk[i - begin];
      for (int k = 0; k < 3; ++k) {
        const bool discrete = kAllModels[k] != ModelKind::kContinuous;
        if (i == 0)
          number(p.models[k].modes);
        else
          track(previous.models[k].modes, p.models[k].modes, discrete);
        const ModalAnalysis& a = p.models[k];
        if (found[k]) continue;
        if (!a.unstable) {
          have_stable[k] = true;
          last_stable_rpm[k] = p.rpm;
          continue;
        }
        found[k] = true;
        result.first_unstable_rpm[k] = p.rpm;
        const Mode* worst = nullptr;
        for (const Mode& m : a.modes)
          if (!worst || (discrete ? std::abs(m.z) > std::abs(worst->z) : m.s.real() > worst->s.real())) worst = &m;
        result.first_unstable_mode[k] = worst->label;
        result.first_unstable_frequency_hz[k] = worst->frequency_hz;
        if (have_stable[k] && o.refine)
          result.boundary_rpm[k] = refine_boundary(c, kAllModels[k], last_stable_rpm[k], p.rpm);
      }
      if (on_point) on_point(p);
      previous = p;
      if (o.keep_points) result.points.push_back(p);
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace amcd::linearize
