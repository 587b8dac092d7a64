#include "amcd/apps/sweep_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <fstream>
#include <memory>
#include <mutex>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

#ifdef AMCD_HAVE_MPI
#include <mpi.h>
#endif

#include "amcd/apps/case_options.hpp"
#include "amcd/apps/output_files.hpp"
#include "amcd/apps/plot.hpp"
#include "amcd/linearize/campbell.hpp"
#include "amcd/optimize/metrics.hpp"

namespace amcd::apps {

namespace {

std::string where(const std::string& path, const toml::node& node, const std::string& key) {
  return path + ":" + std::to_string(node.source().begin.line) + ": " + key;
}

std::optional<double> number_of(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

// Keys of a table in file order (toml++ tables iterate sorted by key).
std::vector<std::pair<std::string, const toml::node*>> in_file_order(const toml::table& t) {
  std::vector<std::pair<std::string, const toml::node*>> out;
  for (auto&& [k, node] : t) out.emplace_back(std::string(k.str()), &node);
  std::stable_sort(out.begin(), out.end(), [](const auto& a, const auto& b) {
    return a.second->source().begin.line < b.second->source().begin.line ||
           (a.second->source().begin.line == b.second->source().begin.line &&
            a.second->source().begin.column < b.second->source().begin.column);
  });
  return out;
}

bool numeric_key(const std::string& key) {
  for (const auto& k : case_keys())
    if (k == key) return key != "integrator" && key != "fix_radial" && key != "warp_harmonics" && key != "substeps";
  return false;
}

void check_key(const std::string& key, const std::string& at) {
  if (!numeric_key(key)) {
    std::string known;
    for (const auto& k : case_keys())
      if (numeric_key(k)) known += (known.empty() ? "" : ", ") + k;
    throw InputError(at + ": unknown parameter (known: " + known + ")");
  }
}

}  // namespace

long Study::cases() const {
  if (monte_carlo) return count;
  long n = 1;
  for (const auto& g : grid) n *= static_cast<long>(g.values.size());
  return n;
}

std::vector<std::string> Study::parameter_names() const {
  std::vector<std::string> out;
  if (monte_carlo)
    for (const auto& d : distributions) out.push_back(d.name);
  else
    for (const auto& g : grid) out.push_back(g.name);
  return out;
}

std::vector<double> Study::parameters(long i) const {
  std::vector<double> out;
  if (monte_carlo) {
    // Each case has its own generator, seeded from (seed, case): the same numbers whoever runs it.
    std::seed_seq sequence{static_cast<unsigned>(seed & 0xffffffffu), static_cast<unsigned>(seed >> 32),
                           static_cast<unsigned>(i & 0xffffffff), static_cast<unsigned>(static_cast<unsigned long long>(i) >> 32)};
    std::mt19937_64 random(sequence);
    for (const auto& d : distributions) {
      if (d.normal) out.push_back(std::normal_distribution<double>(d.a, d.b)(random));
      else out.push_back(std::uniform_real_distribution<double>(d.a, d.b)(random));
    }
    return out;
  }
  out.resize(grid.size());
  long rest = i;
  for (std::size_t k = grid.size(); k-- > 0;) {
    const long n = static_cast<long>(grid[k].values.size());
    out[k] = grid[k].values[rest % n];
    rest /= n;
  }
  return out;
}

Study read_study(const std::string& path) {
  toml::table file;
  try {
    file = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    if (e.source().begin.line == 0 && e.source().path == nullptr)
      throw InputError("--study " + path + ": cannot read the file (" + std::string(e.description()) + ")");
    throw InputError(path + ":" + std::to_string(e.source().begin.line) + ": malformed TOML: " + std::string(e.description()));
  }
  Study s;
  s.path = path;
  for (const auto& [key, node] : in_file_order(file)) {
    if (key == "case") {
      const auto* t = node->as_table();
      if (!t) throw InputError(where(path, *node, "[case]") + ": must be a table");
      apply_case_table(*t, path, s.base);
    } else if (key == "grid" || key == "monte_carlo" || key == "metrics") {
      if (!node->as_table()) throw InputError(where(path, *node, key) + ": must be a table");
    } else if (key == "out" || key == "output") {
      const auto* str = node->as_string();
      if (str) s.out = str->get();
      else if (const auto* t = node->as_table(); t && (*t)["file"].as_string()) s.out = (*t)["file"].as_string()->get();
      else throw InputError(where(path, *node, key) + ": must be a file name string (or a table with file = \"...\")");
    } else {
      throw InputError(where(path, *node, key) + ": unknown section (known: [case], [grid], [monte_carlo], [metrics], out)");
    }
  }
  const toml::table* grid = file["grid"].as_table();
  const toml::table* mc = file["monte_carlo"].as_table();
  if (grid && mc) throw InputError(path + ": give either [grid] or [monte_carlo], not both");
  if (!grid && !mc) throw InputError(path + ": no [grid] or [monte_carlo] table: nothing is varied");
  if (grid) {
    for (const auto& [key, node] : in_file_order(*grid)) {
      const std::string at = where(path, *node, "[grid] " + key);
      check_key(key, at);
      Study::Grid g{key, {}};
      if (const auto* list = node->as_array()) {
        for (const auto& item : *list) {
          const auto v = number_of(item);
          if (!v || !std::isfinite(*v)) throw InputError(at + ": every value must be a finite number");
          g.values.push_back(*v);
        }
      } else if (const auto* range = node->as_table()) {
        auto get = [&](const char* name) -> double {
          const toml::node* n = (*range)[name].node();
          const auto v = n ? number_of(*n) : std::nullopt;
          if (!v || !std::isfinite(*v)) throw InputError(at + ": a range needs finite numbers from, to, step");
          return *v;
        };
        const double a = get("from"), b = get("to"), step = get("step");
        if (!(step > 0.0)) throw InputError(at + ": step must be > 0");
        if (b < a) throw InputError(at + ": empty range (to < from)");
        const long n = static_cast<long>(std::floor((b - a) / step + 1e-9)) + 1;
        if (n > 1000000) throw InputError(at + ": more than a million values");
        for (long i = 0; i < n; ++i) g.values.push_back(a + i * step);
      } else {
        throw InputError(at + ": must be a list of values or { from = A, to = B, step = S }");
      }
      if (g.values.empty()) throw InputError(at + ": empty list of values");
      for (double v : g.values) {  // each value must make a valid case
        SimulationCase probe = s.base;
        set_case_parameter(probe, key, v, at);
      }
      s.grid.push_back(std::move(g));
    }
    if (s.grid.empty()) throw InputError(path + ": [grid] varies nothing");
    if (s.cases() > 100000000L) throw InputError(path + ": the grid has more than 1e8 cases");
  } else {
    s.monte_carlo = true;
    bool have_count = false;
    for (const auto& [key, node] : in_file_order(*mc)) {
      const std::string at = where(path, *node, "[monte_carlo] " + key);
      if (key == "count") {
        const auto* i = node->as_integer();
        if (!i || i->get() < 1 || i->get() > 100000000) throw InputError(at + ": must be a whole number in 1..1e8");
        s.count = static_cast<long>(i->get());
        have_count = true;
      } else if (key == "seed") {
        const auto* i = node->as_integer();
        if (!i || i->get() < 0) throw InputError(at + ": must be a whole number >= 0");
        s.seed = static_cast<unsigned long long>(i->get());
      } else {
        check_key(key, at);
        const auto* t = node->as_table();
        if (!t || t->size() != 1) throw InputError(at + ": must be { normal = [mean, sd] } or { uniform = [low, high] }");
        const auto entry = t->begin();  // the iterator owns the key/value proxy: keep it alive
        const std::string kind(entry->first.str());
        const auto* pair = entry->second.as_array();
        if ((kind != "normal" && kind != "uniform") || !pair || pair->size() != 2)
          throw InputError(at + ": must be { normal = [mean, sd] } or { uniform = [low, high] }");
        const auto a = number_of((*pair)[0]), b = number_of((*pair)[1]);
        if (!a || !b || !std::isfinite(*a) || !std::isfinite(*b)) throw InputError(at + ": the two numbers must be finite");
        Study::Distribution d{key, kind == "normal", *a, *b};
        if (d.normal && !(d.b >= 0.0)) throw InputError(at + ": the standard deviation must be >= 0");
        if (!d.normal && !(d.b > d.a)) throw InputError(at + ": uniform needs low < high");
        s.distributions.push_back(d);
      }
    }
    if (!have_count) throw InputError(path + ": [monte_carlo] needs count = N (N >= 1)");
    if (s.distributions.empty()) throw InputError(path + ": [monte_carlo] varies nothing");
  }
  if (const toml::table* m = file["metrics"].as_table()) {
    for (const auto& [key, node] : in_file_order(*m)) {
      const std::string at = where(path, *node, "[metrics] " + key);
      if (key == "linear") {
        const auto* b = node->as_boolean();
        if (!b) throw InputError(at + ": must be true or false");
        s.linear = b->get();
      } else if (key == "linear_rpm_step") {
        const auto v = number_of(*node);
        if (!v || !(*v > 0.0) || !std::isfinite(*v)) throw InputError(at + ": must be a number > 0");
        s.linear_rpm_step = *v;
      } else {
        throw InputError(at + ": unknown key (known: linear, linear_rpm_step)");
      }
    }
  }
  if (std::string problem = validate_case(s.base); !problem.empty()) throw InputError(path + ": [case]: " + problem);
  return s;
}

namespace {

#ifdef AMCD_HAVE_MPI
const char* const kMpiNote = "";
#else
const char* const kMpiNote = " (built without MPI: threads only)";
#endif

const char* const kMetricColumns[] = {"gprms", "gppp", "saturation_pct", "crbar", "cru", "touchdown"};
const char* const kLinearColumns[] = {"first_unstable_continuous", "first_unstable_sampled", "first_unstable_simulation",
                                      "sensitivity_peak"};

std::string cell(double v) {
  if (!std::isfinite(v)) return "";
  return format_number(v);
}

std::string header_of(const Study& s) {
  std::string h = "case";
  for (const auto& n : s.parameter_names()) h += "," + n;
  for (const char* m : kMetricColumns) h += std::string(",") + m;
  if (s.linear)
    for (const char* m : kLinearColumns) h += std::string(",") + m;
  return h + ",status";
}

/// One case, start to finish: its row of the output (no newline).
std::string run_case(const Study& s, long i) {
  const std::vector<double> values = s.parameters(i);
  const std::vector<std::string> names = s.parameter_names();
  std::string row = std::to_string(i);
  for (double v : values) row += "," + format_number(v);
  SimulationCase c = s.base;
  std::string status = "ok";
  try {
    for (std::size_t k = 0; k < names.size(); ++k) set_case_parameter(c, names[k], values[k], names[k]);
  } catch (const ParameterError&) {
    status = "invalid";
  }
  if (status == "ok")
    if (!validate_case(c).empty()) status = "invalid";
  optimize::Metrics m;
  bool simulated = false;
  if (status == "ok") {
    try {
      const SimulationResult r = simulate(c);
      m = optimize::metrics_of(r);
      simulated = true;
      if (r.status == RunStatus::kTouchdown) status = "touchdown";
      if (r.status == RunStatus::kDiverged) status = "diverged";
    } catch (const EquilibriumError&) {
      status = "no_equilibrium";
    } catch (const std::exception&) {
      status = "invalid";
    }
  }
  if (simulated)
    row += "," + cell(m.gprms) + "," + cell(m.gppp) + "," + cell(m.saturation_pct) + "," + cell(m.crbar) + "," + cell(m.cru) +
           "," + (m.touchdown ? "1" : "0");
  else
    row += std::string(",,,,,,") + (status == "no_equilibrium" ? "1" : "");
  if (s.linear) {
    std::array<std::optional<double>, 3> first{};
    double peak = NAN;
    if (status == "ok" || status == "touchdown" || status == "diverged") {
      try {
        linearize::CampbellOptions o;
        o.rpm_min = std::min(c.run.rpm_initial, c.run.duration > 0 ? c.run.rpm_initial : c.run.rpm_final);
        o.rpm_max = std::max(c.run.rpm_initial, c.run.duration > 0 ? c.run.rpm_initial : c.run.rpm_final);
        o.rpm_step = s.linear_rpm_step;
        o.threads = 1;
        o.transmissibility = false;
        o.keep_points = false;
        const auto r = linearize::campbell(c, o);
        first = r.first_unstable_rpm;
        peak = 0.0;
        for (double rpm : {o.rpm_min, 0.5 * (o.rpm_min + o.rpm_max), o.rpm_max})
          for (const auto& loop : linearize::loop_responses(linearize::linearize(c, rpm), linearize::ModelKind::kSampled, 300))
            peak = std::max(peak, loop.peak);
      } catch (const std::exception&) {
      }
    }
    for (const auto& f : first) row += "," + (f ? cell(*f) : std::string());
    row += "," + cell(peak);
  }
  return row + "," + status;
}

/// Completed rows of an existing output (whole lines with the right cell count), by case.
std::map<long, std::string> read_done(const std::string& path, const std::string& header, std::size_t cells) {
  std::map<long, std::string> done;
  std::ifstream in(path, std::ios::binary);
  if (!in) return done;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::size_t pos = 0;
  bool header_seen = false;
  while (pos < text.size()) {
    const std::size_t end = text.find('\n', pos);
    if (end == std::string::npos) break;  // a partial last line: the run was killed mid-write
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line != header)
        throw InputError("--resume: " + path + " has the header\n  " + line + "\nbut this study writes\n  " + header +
                         "\n(a different study?); remove the file or give another --out");
      header_seen = true;
      continue;
    }
    if (static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1 != cells) continue;
    try {
      done[std::stol(line.substr(0, line.find(',')))] = line;
    } catch (const std::exception&) {
    }
  }
  return done;
}

struct SweepOptions {
  std::string study, out;
  int threads = 0;
  bool resume = false, no_plot = false;
};

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const double x = p * (v.size() - 1);
  const std::size_t k = static_cast<std::size_t>(x);
  return k + 1 < v.size() ? v[k] + (x - k) * (v[k + 1] - v[k]) : v[k];
}

void summarize(const Study& s, const std::string& out, const std::map<long, std::string>& rows, bool plot) {
  using nlohmann::json;
  const std::vector<std::string> names = s.parameter_names();
  const std::size_t first_metric = 1 + names.size();
  auto cells_of = [](const std::string& row) {
    std::vector<std::string> c;
    std::stringstream in(row);
    std::string x;
    while (std::getline(in, x, ',')) c.push_back(x);
    if (!row.empty() && row.back() == ',') c.push_back("");
    return c;
  };
  std::vector<std::string> metric_names(std::begin(kMetricColumns), std::end(kMetricColumns));
  if (s.linear) metric_names.insert(metric_names.end(), std::begin(kLinearColumns), std::end(kLinearColumns));
  json j;
  j["study"] = s.path;
  j["cases"] = rows.size();
  long touchdown = 0, saturated = 0, unstable = 0, simulation_unstable = 0, good = 0, failed = 0;
  std::map<std::string, std::vector<double>> values;
  std::map<std::string, std::pair<double, long>> best;
  for (const auto& [i, row] : rows) {
    const auto c = cells_of(row);
    const std::string status = c.back();
    const bool ok = status == "ok";
    if (!ok) ++failed;
    const bool td = c[first_metric + 5] == "1";
    const bool sat = !c[first_metric + 2].empty() && std::stod(c[first_metric + 2]) > 0.0;
    bool unst = false;
    if (s.linear) unst = !c[first_metric + 7].empty();  // sampled loop unstable somewhere in the range
    if (s.linear) simulation_unstable += !c[first_metric + 8].empty();  // the simulation's own integration
    touchdown += td || status == "no_equilibrium";
    saturated += sat;
    unstable += unst;
    good += ok && !td && !sat && !unst;
    for (std::size_t k = 0; k < metric_names.size(); ++k) {
      const std::string& v = c[first_metric + k];
      if (v.empty() || metric_names[k] == "touchdown") continue;
      const double x = std::stod(v);
      values[metric_names[k]].push_back(x);
      if (ok && !td && (!best.count(metric_names[k]) || x < best[metric_names[k]].first)) best[metric_names[k]] = {x, i};
    }
  }
  const double n = static_cast<double>(rows.size());
  if (s.monte_carlo) {
    j["yield"] = {{"no_touchdown", 1.0 - touchdown / n}, {"no_saturation", 1.0 - saturated / n},
                  {"stable", s.linear ? json(1.0 - unstable / n) : json(nullptr)},
                  {"simulation_stable", s.linear ? json(1.0 - simulation_unstable / n) : json(nullptr)},
                  {"all", good / n}};
    j["yield_definitions"] = "stable: the sampled closed loop (the hardware) over the case's rpm range; "
                             "simulation_stable: the simulation's own integration (AB2 at dt); "
                             "all: no touchdown, no saturation and stable";
    json pct;
    for (const auto& [name, v] : values)
      pct[name] = {{"p05", percentile(v, 0.05)}, {"p50", percentile(v, 0.5)}, {"p95", percentile(v, 0.95)}};
    j["percentiles"] = pct;
  } else {
    json b;
    for (const auto& [name, p] : best) {
      json params;
      const auto vals = s.parameters(p.second);
      for (std::size_t k = 0; k < names.size(); ++k) params[names[k]] = vals[k];
      b[name] = {{"case", p.second}, {"value", p.first}, {"parameters", params}};
    }
    j["best"] = b;
  }
  j["failed_cases"] = failed;
  const std::string summary_path = out + ".summary.json";
  if (std::FILE* f = std::fopen(summary_path.c_str(), "w")) {
    std::fprintf(f, "%s\n", j.dump(2).c_str());
    std::fclose(f);
  }
  std::printf(" amcd sweep: %zu cases of %s (%s); summary %s\n", rows.size(), s.path.c_str(),
              s.monte_carlo ? "Monte Carlo" : "grid", summary_path.c_str());
  if (s.monte_carlo) {
    char stable_text[96] = "";
    if (s.linear)
      std::snprintf(stable_text, sizeof stable_text, ", stable (sampled loop) %.1f%%, simulation stable %.1f%%",
                    100 * (1 - unstable / n), 100 * (1 - simulation_unstable / n));
    std::printf("   yield: no touchdown %.1f%%, no saturation %.1f%%%s, all %.1f%%\n", 100 * (1 - touchdown / n),
                100 * (1 - saturated / n), stable_text, 100 * good / n);
    for (const auto& [name, v] : values)
      std::printf("   %-26s p05 %.5g  p50 %.5g  p95 %.5g\n", name.c_str(), percentile(v, 0.05), percentile(v, 0.5),
                  percentile(v, 0.95));
  } else {
    for (const auto& [name, p] : best) std::printf("   best %-22s %.5g at case %ld\n", name.c_str(), p.first, p.second);
  }
  if (!plot) return;
  // Pictures: heat maps over the first two grid parameters, or histograms of the Monte Carlo metrics.
  const std::string stem = out.size() > 4 && out.substr(out.size() - 4) == ".csv" ? out.substr(0, out.size() - 4) : out;
  const std::string data = gnuplot_quote(out);
  std::string script = "set datafile separator ','\nset terminal pngcairo size 1200,800\n";
  const int shown = 5;  // gprms .. cru
  if (!s.monte_carlo && names.size() >= 2) {
    script += "set output " + gnuplot_quote(stem + "_heatmaps.png") + "\nset multiplot layout 2,3 title 'amcd sweep: " +
              s.path + "' noenhanced\nset view map\nset xlabel '" + names[0] + "' noenhanced\nset ylabel '" + names[1] +
              "' noenhanced\n";
    for (int k = 0; k < shown; ++k)
      script += "set title '" + metric_names[k] + "' noenhanced\nsplot " + data + " skip 1 using 2:3:" +
                std::to_string(first_metric + k + 1) + " with points pt 5 ps 2 palette notitle\n";
    script += "unset multiplot\n";
  } else {
    script += "set output " + gnuplot_quote(stem + (s.monte_carlo ? "_histograms.png" : "_metrics.png")) +
              "\nset multiplot layout 2,3 title 'amcd sweep: " + s.path + "' noenhanced\nset style fill solid 0.6\n";
    for (int k = 0; k < shown; ++k) {
      const auto& v = values[metric_names[k]];
      if (v.empty()) continue;
      if (s.monte_carlo) {
        const double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
        const double width = hi > lo ? (hi - lo) / 30 : 1.0;
        script += "set title '" + metric_names[k] + "' noenhanced\nbin(x)=" + format_number(width) + "*(floor(x/" +
                  format_number(width) + ")+0.5)\nplot " + data + " skip 1 using (bin(column(" + std::to_string(first_metric + k + 1) +
                  "))):(1.0) smooth freq with boxes notitle\n";
      } else {
        script += "set title '" + metric_names[k] + "' noenhanced\nset xlabel '" + names[0] + "' noenhanced\nplot " + data +
                  " skip 1 using 2:" + std::to_string(first_metric + k + 1) + " with linespoints notitle\n";
      }
    }
    script += "unset multiplot\n";
  }
  if (std::string e = run_gnuplot(script); !e.empty()) std::fprintf(stderr, "amcd sweep: plot: %s\n", e.c_str());
}

int run_sweep(const SweepOptions& o) {
  int rank = 0, size = 1;
#ifdef AMCD_HAVE_MPI
  int provided = 0;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  struct Finalize {
    ~Finalize() { MPI_Finalize(); }
  } finalize;
#endif
  const Study s = read_study(o.study);
  const std::string out = !o.out.empty() ? o.out : s.out;
  if (out.empty()) throw InputError("--out FILE.csv is required (or out = \"FILE.csv\" in the study)");
  if (o.threads < 0 || o.threads > 1024) throw InputError("--threads must be in 0..1024 (0: all cores)");
  const std::string header = header_of(s);
  const std::size_t cells = static_cast<std::size_t>(std::count(header.begin(), header.end(), ',')) + 1;
  const long total = s.cases();

  // Rank 0 owns the file: what is already done (--resume), then the header.
  std::map<long, std::string> done;
  std::unique_ptr<OutputFile> file;
  if (rank == 0) {
    if (o.resume) done = read_done(out, header, cells);
    file = std::make_unique<OutputFile>(out, "--out");
    std::fprintf(file->get(), "%s\n", header.c_str());
    for (const auto& [i, row] : done) std::fprintf(file->get(), "%s\n", row.c_str());
    file->flush();
    std::fprintf(stderr, "amcd sweep: %ld cases, %zu already done, %d rank(s)%s\n", total, done.size(), size,
                 kMpiNote);
  }
  // Every rank learns which cases are done.
  std::vector<char> is_done(static_cast<std::size_t>(total), 0);
  for (const auto& [i, row] : done)
    if (i >= 0 && i < total) is_done[i] = 1;
#ifdef AMCD_HAVE_MPI
  if (size > 1) MPI_Bcast(is_done.data(), static_cast<int>(total), MPI_CHAR, 0, MPI_COMM_WORLD);
#endif
  std::vector<long> mine;
  for (long i = rank; i < total; i += size)
    if (!is_done[i]) mine.push_back(i);
  long todo_all = 0;
  for (char d : is_done) todo_all += !d;

  // Workers compute; the main thread writes (rank 0) or sends (others): MPI from one thread only.
  std::mutex lock;
  std::condition_variable ready;
  std::deque<std::string> results;
  std::atomic<std::size_t> next{0};
  std::atomic<int> running{0};
  int threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<std::size_t>(1, mine.size()))));
  running = threads;
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&]() {
      for (std::size_t k; (k = next.fetch_add(1)) < mine.size();) {
        std::string row = run_case(s, mine[k]);
        std::lock_guard<std::mutex> g(lock);
        results.push_back(std::move(row));
        ready.notify_one();
      }
      std::lock_guard<std::mutex> g(lock);
      --running;
      ready.notify_one();
    });
  const auto start = std::chrono::steady_clock::now();
  auto last = start;
  long written = 0;
  int ranks_finished = 1;  // rank 0 counts itself when its workers are done
  auto write_row = [&](const std::string& row) {
    std::fprintf(file->get(), "%s\n", row.c_str());
    file->flush();
    ++written;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last).count() >= 1.0 || written == todo_all) {
      last = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      const double rate = written / std::max(elapsed, 1e-9);
      std::fprintf(stderr, "amcd sweep: %ld/%ld done, %.2f cases/s, about %.0f s left\n", written + static_cast<long>(done.size()),
                   total, rate, (todo_all - written) / std::max(rate, 1e-9));
    }
  };
  bool local_done = false;
  while (true) {
    std::deque<std::string> batch;
    {
      std::unique_lock<std::mutex> g(lock);
      ready.wait_for(g, std::chrono::milliseconds(20), [&] { return !results.empty() || running == 0; });
      batch.swap(results);
      local_done = running == 0 && results.empty();
    }
    for (const std::string& row : batch) {
      if (rank == 0) {
        write_row(row);
      } else {
#ifdef AMCD_HAVE_MPI
        MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, 1, MPI_COMM_WORLD);
#endif
      }
    }
#ifdef AMCD_HAVE_MPI
    if (rank == 0 && size > 1) {  // rows and end-of-work notes from the other ranks
      int flag = 1;
      while (flag) {
        MPI_Status st;
        MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &st);
        if (!flag) break;
        int n = 0;
        MPI_Get_count(&st, MPI_CHAR, &n);
        std::string row(static_cast<std::size_t>(n), '\0');
        MPI_Recv(row.data(), n, MPI_CHAR, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (st.MPI_TAG == 1) write_row(row);
        else ++ranks_finished;
      }
    }
#endif
    if (local_done) {
      if (rank != 0) {
#ifdef AMCD_HAVE_MPI
        char none = 0;
        MPI_Send(&none, 0, MPI_CHAR, 0, 2, MPI_COMM_WORLD);
#endif
        break;
      }
      if (ranks_finished >= size) break;
    }
  }
  for (auto& t : pool) t.join();
  if (rank != 0) return kExitOk;

  // The finished file, sorted by case: the same bytes however the work was split.
  file.reset();
  std::map<long, std::string> all = read_done(out, header, cells);
  {
    const std::string tmp = out + ".sorting";
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw InputError("--out " + out + ": cannot write " + tmp);
    std::fprintf(f, "%s\n", header.c_str());
    for (const auto& [i, row] : all) std::fprintf(f, "%s\n", row.c_str());
    std::fclose(f);
    std::rename(tmp.c_str(), out.c_str());
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "amcd sweep: %ld cases computed in %.1f s (%.2f cases/s) on %d rank(s) x %d thread(s)\n", written,
               seconds, written / std::max(seconds, 1e-9), size, threads);
  if (static_cast<long>(all.size()) != total)
    throw std::runtime_error("the output has " + std::to_string(all.size()) + " of " + std::to_string(total) + " cases");
  summarize(s, out, all, !o.no_plot);
  return kExitOk;
}

}  // namespace

std::function<int()> add_sweep_command(CLI::App& app) {
  auto o = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "Grid or Monte Carlo study of full nonlinear runs (TOML study file), on threads and MPI ranks, streamed to "
               "a CSV that --resume completes; summary, heat maps or histograms");
  sub->add_option("--study", o->study, "study file: [case], [grid] or [monte_carlo], [metrics]")->required();
  sub->add_option("--out", o->out, "output CSV: case, the varied parameters, gprms,gppp,saturation_pct,crbar,cru,touchdown,...");
  sub->add_option("--threads", o->threads, "worker threads per rank [default 0: all cores]");
  sub->add_flag("--resume", o->resume, "keep the cases already in --out and compute only the missing ones");
  sub->add_flag("--no-plot", o->no_plot, "skip the heat maps / histograms");
  return [o]() { return run_sweep(*o); };
}

}  // namespace amcd::apps
