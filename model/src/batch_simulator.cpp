#include "amcd/model/batch_simulator.hpp"

#include "amcd/model/errors.hpp"

#include <atomic>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "amcd/model/interrupt.hpp"
#include "amcd/model/pack.hpp"
#include "amcd/model/step.hpp"
#include "run_start.hpp"

namespace amcd {

namespace {

// Cases that share a stream, by their positions in the cases given.
struct Stream {
  std::span<const SimulationCase> cases;
  std::vector<std::size_t> members;
  const BatchOptions* options = nullptr;
  std::vector<BatchCaseResult>* results = nullptr;
};

// A lane's case: the scalar bookkeeping simulate() keeps in locals.
struct LaneCase {
  long index = -1;  // position in the cases given; -1: the lane is idle (runs a copy, unrecorded)
  long sample = 0;          // samples taken
  long interval_start = 0;  // the sample the current print interval started at (NP = sample - this)
  bool by_duration = false, spin_down = false;
  double duration = 0.0, rpm_final = 0.0;
  PlantParameters plant;  // for the touchdown check's slow path and the rpm at a stop
  bool finish = false;    // the run ends after this sample (its last print)
  bool stopped = false;   // ... because keep_running said so
  bool rejected = false;  // the gap check refused a gap in this sample: the run stops here
  RunStatus status = RunStatus::kCompleted;
  TouchdownEvent event;
  StateVector<double> stop_state{};  // the state at the stop
  IntervalStatistics stop_stats;     // the interval's statistics at the stop
  double stop_time = 0.0;
  SimulationResult result;
};

template <int N>
class Engine {
 public:
  using P = Pack<N>;
  using M = Mask<N>;

  explicit Engine(const Stream& stream) : stream_(stream) {
    const SimulationCase& first = stream.cases[stream.members.front()];
    run_ = first.run;
    // The integers and flags every lane shares (batch_compatible).
    plant_.warp.harmonic_count = first.plant.warp.harmonic_count;
    plant_.warp.trigonometry = first.plant.warp.trigonometry;
    for (int h = 0; h < WarpParameters::kMaxHarmonics; ++h) plant_.warp.harmonics[h].order = first.plant.warp.harmonics[h].order;
    plant_.radial_resolution = first.plant.radial_resolution;
    plant_.bearings_enabled = first.plant.bearings_enabled;
    if (first.controller_blocks) lane_controllers_.resize(N);  // a stream of cases with controller blocks
  }

  // The whole stream, in lock-step. Inlined into each per-CPU clone (run_stream_N below).
  AMCD_PHYSICS void run() {
    for (int l = 0; l < N; ++l) take_next_case(l);
    if (lane_controllers_.empty()) run_samples(PackedPd{});
    else run_samples(LaneCommands{this});
  }

 private:
  // Every sample of the stream, the command from `command` (the packed PD, or the lanes' own).
  template <class Command>
  AMCD_PHYSICS void run_samples(Command command) {
    long steps = 0;
    while (owned_lanes() > 0) {
      observed_ = false;
      alive_ = owned_;
      controller_step(plant_, controller_, run_, step_, GapCheck{this}, Collect{this}, nullptr, command);
      time_ = time_ + run_.time_step;
      end_of_sample();
      if ((++steps & 0x7fff) == 0) check_interrupt();
    }
  }

  // A lane's own controller in a stream of cases with controller blocks: its blocks (any
  // structure, any parameters), its limits and set points, its memory, all in double.
  struct LaneController {
    std::optional<blocks::DiscreteController> blocks;  // empty: the case runs the listing's PD
    ControllerParameters parameters;                   // the set points in effect (the step added)
    BlockControllerMemory<double> block_memory;        // the blocks' states
    BasicControllerMemory<double> memory;              // the listing's PD: previous errors
  };
  struct LaneCommands {
    Engine* e;
    AMCD_PHYSICS BasicControllerOutput<P> operator()(const Gaps<P>& gaps, const StateVector<P>& x,
                                                     const WarpPhase<P>& phase) const {
      return e->lane_commands(gaps, x, phase);
    }
  };
  // Block 3000 lane by lane: each lane's controller on its gaps, spin rate and rim angle, in the
  // very double operations simulate() does, so every lane keeps its single run's bits.
  [[gnu::noinline]] BasicControllerOutput<P> lane_commands(const Gaps<P>& gaps, const StateVector<P>& x,
                                                           const WarpPhase<P>& phase) {
    BasicControllerOutput<P> out;
    const P spin_rate = x[kH3] / plant_.rim.inertia_polar;  // OMG3, rad/s, as controller_step computes it
    for (int l = 0; l < N; ++l) {
      LaneController& lane = lane_controllers_[l];
      Gaps<double> g{};
      for (int i = 0; i < kStations; ++i) g.axial[i] = gaps.axial[i][l], g.radial[i] = gaps.radial[i][l];
      const blocks::TwoPerRev<double> two_per_rev{phase.sin2[l], phase.cos2[l]};
      const ControllerOutput o =
          lane.blocks ? block_command(lane.parameters, *lane.blocks, g, spin_rate[l], x[kTH3][l], lane.block_memory,
                                      lanes_[l].plant.warp.axial_phase == 0.0 ? &two_per_rev : nullptr)
                      : controller_sample(lane.parameters, run_.time_step, g, lane.memory);
      for (int k = 0; k < blocks::kLoops; ++k) out.current[k].set(l, o.current[k]);
      out.supply_current.set(l, o.supply_current);
      out.station_a_negative_limit.set(l, o.station_a_negative_limit);
      out.station_a_positive_limit.set(l, o.station_a_positive_limit);
    }
    return out;
  }

  struct GapCheck {
    Engine* e;
    // The fast bound of detail::gaps_clear on every lane; lanes that fail it go to the slow,
    // per-lane check (the same function simulate() calls).
    AMCD_PHYSICS bool operator()(const StateVector<P>& at, const Gaps<P>& gaps) const {
      const P bound = abs(at[kX3]) + e->plant_.rim.radius * (abs(at[kTH1]) + abs(at[kTH2])) + e->warp_limit_ +
                      0.0 * (at[kX1] + at[kX2]) + 0.0 * gaps.radial[0];
      const M clear = bound * (1.0 + 1e-12) < e->touchdown_gap_;
      if (all(clear || !e->alive_)) return true;
      return e->check_lanes(clear, at, gaps);
    }
  };
  struct Collect {
    Engine* e;
    // Block 6000 and the print check of simulate(), every lane at once.
    AMCD_PHYSICS void operator()(const SampleOutputs<P>& o) const {
      e->observed_ = true;
      e->stats_.collect(o.gaps, o.command);
      const M prints = e->time_ >= e->time_print_ && e->alive_;
      if (any(prints)) e->print_lanes(prints, o.derivative[kTH3]);
    }
  };

  int owned_lanes() const {
    int n = 0;
    for (int l = 0; l < N; ++l) n += lanes_[l].index >= 0;
    return n;
  }

  // Lanes that failed the fast bound: the per-lane check; a refused gap ends that lane's run.
  [[gnu::noinline]] bool check_lanes(const M& clear, const StateVector<P>& at, const Gaps<P>& gaps) {
    for (int l = 0; l < N; ++l) {
      if (clear[l] || !alive_[l]) continue;
      StateVector<double> x;
      for (std::size_t i = 0; i < kStateSize; ++i) x[i] = at[i][l];
      Gaps<double> g;
      for (int i = 0; i < kSegments; ++i) g.segment[i] = gaps.segment[i][l];
      for (int i = 0; i < kStations; ++i) g.axial[i] = gaps.axial[i][l], g.radial[i] = gaps.radial[i][l];
      LaneCase& lane = lanes_[l];
      TouchdownEvent event;
      if (detail::gaps_clear(lane.plant, x, g, warp_limit_[l], touchdown_gap_[l], event)) continue;
      alive_.set(l, false);
      if (lane.index < 0) continue;  // an idle lane: nothing to record
      lane.rejected = true;
      lane.event = event;
      for (std::size_t i = 0; i < kStateSize; ++i) lane.stop_state[i] = step_.state[i][l];
      lane.stop_time = time_[l];
      lane.stop_stats = stats_.lane(l, lane.sample + (observed_ ? 1 : 0) - lane.interval_start);
    }
    return any(alive_);
  }

  // The listing's print (block 8000) on the lanes due: the row, the restart, the end test.
  [[gnu::noinline]] void print_lanes(const M& prints, const P& spin_rate) {
    for (int l = 0; l < N; ++l) {
      if (!prints[l]) continue;
      LaneCase& lane = lanes_[l];
      time_print_.set(l, time_print_[l] + run_.print_interval);
      const double rpm = rpm_from_spin_rate(spin_rate[l]);
      IntervalStatistics s = stats_.lane(l, lane.sample + 1 - lane.interval_start);
      const double time = time_[l];
      const IntervalRow row = s.print_and_restart(time, rpm);
      stats_.set_lane(l, s);
      lane.interval_start = lane.sample + 1;
      if (lane.index < 0) continue;
      lane.result.rows.push_back(row);
      if (lane.by_duration)
        lane.finish = time >= lane.duration - run_.time_step / 2.0;
      else
        lane.finish = lane.spin_down ? !(rpm > lane.rpm_final) : !(rpm < lane.rpm_final);
      const auto& keep_running = stream_.options->keep_running;
      if (!lane.finish && keep_running && !keep_running(static_cast<std::size_t>(lane.index), row))
        lane.finish = lane.stopped = true;
    }
  }

  // After a sample: lanes whose run ended give their result and take the next case.
  void end_of_sample() {
    bool any_ended = false;
    for (int l = 0; l < N; ++l) {
      LaneCase& lane = lanes_[l];
      if (lane.index < 0) continue;
      if (lane.rejected) {  // simulate()'s stop()
        SimulationResult& r = lane.result;
        r.status = detail::finite_state(lane.stop_state) ? RunStatus::kTouchdown : RunStatus::kDiverged;
        lane.event.time = lane.stop_time;
        lane.event.rpm = rpm_from_spin_rate(lane.stop_state[kH3] / lane.plant.rim.inertia_polar);
        if (lane.stop_stats.samples() > 0) {
          r.rows.push_back(lane.stop_stats.print_and_restart(lane.stop_time, lane.event.rpm));
          r.last_row_partial = true;
        }
        r.touchdown = lane.event;
        r.samples = lane.sample;
      } else {
        ++lane.sample;
        if (!lane.finish) continue;
        lane.result.samples = lane.sample;
      }
      BatchCaseResult& out = (*stream_.results)[static_cast<std::size_t>(lane.index)];
      out.result = std::move(lane.result);
      out.stopped = lane.stopped;
      if (stream_.options->on_case_done) stream_.options->on_case_done(static_cast<std::size_t>(lane.index), out);
      take_next_case(l);
      any_ended = true;
    }
    if (any_ended)  // idle lanes restart their copy, so they never run far past a case's end
      for (int l = 0; l < N; ++l)
        if (lanes_[l].index < 0) load_idle(l);
  }

  // Lane l takes the stream's next valid case, or becomes idle.
  void take_next_case(int l) {
    while (next_ < stream_.members.size()) {
      const std::size_t index = stream_.members[next_++];
      const SimulationCase& c = stream_.cases[index];
      try {
        detail::RunStart start = detail::start_run(c);
        load(l, c, start);
        LaneCase& lane = lanes_[l];
        lane = LaneCase{};
        lane.index = static_cast<long>(index);
        lane.plant = c.plant;
        lane.by_duration = c.run.duration > 0.0;
        lane.spin_down = !lane.by_duration && c.plant.spin_torque < 0.0 && c.run.rpm_final < c.run.rpm_initial;
        lane.duration = c.run.duration;
        lane.rpm_final = c.run.rpm_final;
        lane.result.equilibrium_gap = start.equilibrium_gap;
        owned_.set(l, true);
        if (!idle_start_) {
          idle_case_ = index;
          idle_start_ = std::make_unique<detail::RunStart>(start);
        }
        return;
      } catch (...) {
        (*stream_.results)[index].error = std::current_exception();
        if (stream_.options->on_case_done) stream_.options->on_case_done(index, (*stream_.results)[index]);
      }
    }
    owned_.set(l, false);
    lanes_[l] = LaneCase{};
    if (idle_start_) load_idle(l);
  }

  void load_idle(int l) {
    load(l, stream_.cases[idle_case_], *idle_start_);
    lanes_[l] = LaneCase{};
    lanes_[l].plant = stream_.cases[idle_case_].plant;
  }

  // A run's start into lane l.
  void load(int l, const SimulationCase& c, const detail::RunStart& s) {
    visit_plant_scalars([l](P& lane_value, const double& value) { lane_value.set(l, value); }, plant_, c.plant);
    visit_controller_scalars([l](P& lane_value, const double& value) { lane_value.set(l, value); }, controller_,
                             s.stepped_controller);
    for (std::size_t i = 0; i < kStateSize; ++i) {
      step_.state[i].set(l, s.step.state[i]);
      step_.previous_derivative[i].set(l, s.step.previous_derivative[i]);
    }
    for (int k = 0; k < 6; ++k) step_.memory.previous_error[k].set(l, s.step.memory.previous_error[k]);
    if (!lane_controllers_.empty())
      lane_controllers_[l] = LaneController{s.block_controller, s.stepped_controller, s.step.block_memory, s.step.memory};
    stats_.set_lane(l, s.stats);
    time_.set(l, 0.0);
    time_print_.set(l, -run_.time_step / 2.0);  // TIMEPR = -DELT/2: the first print is at TIME = 0
    warp_limit_.set(l, s.warp_limit);
    touchdown_gap_.set(l, c.run.touchdown_gap);
  }

  const Stream& stream_;
  RunParameters run_;  // the stream's shared step size, print interval, integrator, substeps
  BasicPlantParameters<P> plant_;
  BasicControllerParameters<P> controller_;
  StepState<P> step_;
  BasicIntervalStatistics<P> stats_;
  P time_{}, time_print_{}, warp_limit_{}, touchdown_gap_{};
  M owned_{}, alive_{};  // lanes running a case; those of them not stopped in this sample
  bool observed_ = false;  // this sample's statistics are collected
  std::array<LaneCase, N> lanes_;
  std::vector<LaneController> lane_controllers_;  // N in a stream of cases with controller blocks, else none
  std::size_t next_ = 0;  // next member of the stream to start
  std::size_t idle_case_ = 0;
  std::unique_ptr<detail::RunStart> idle_start_;  // what idle lanes run (the stream's first case)
};

// One clone per instruction set, picked at load time (GCC on x86-64 Linux; elsewhere the
// default only). The whole step loop is inlined into each, at its vector width.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__) && defined(__linux__)
#define AMCD_BATCH_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#define AMCD_BATCH_DISPATCH 1
#else
#define AMCD_BATCH_CLONES
#define AMCD_BATCH_DISPATCH 0
#endif

#define AMCD_RUN_STREAM(n)                                       \
  AMCD_BATCH_CLONES void run_stream_##n(const Stream& stream) {  \
    auto engine = std::make_unique<Engine<n>>(stream);           \
    engine->run();                                               \
  }
AMCD_RUN_STREAM(1)
AMCD_RUN_STREAM(2)
AMCD_RUN_STREAM(4)
AMCD_RUN_STREAM(8)
AMCD_RUN_STREAM(16)
#undef AMCD_RUN_STREAM

}  // namespace

bool batch_compatible(const SimulationCase& a, const SimulationCase& b) {
  const RunParameters &ra = a.run, &rb = b.run;
  const WarpParameters &wa = a.plant.warp, &wb = b.plant.warp;
  if (!(ra.time_step == rb.time_step && ra.print_interval == rb.print_interval && ra.integrator == rb.integrator &&
        ra.substeps == rb.substeps && wa.harmonic_count == wb.harmonic_count && wa.trigonometry == wb.trigonometry &&
        a.plant.radial_resolution == b.plant.radial_resolution && a.plant.bearings_enabled == b.plant.bearings_enabled &&
        a.controller_blocks.has_value() == b.controller_blocks.has_value()))
    return false;
  for (int h = 0; h < WarpParameters::kMaxHarmonics; ++h)
    if (wa.harmonics[h].order != wb.harmonics[h].order) return false;
  return true;
}

const char* batch_instruction_set() {
#if AMCD_BATCH_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return "avx512f";
  if (__builtin_cpu_supports("avx2")) return "avx2";
#endif
  return "baseline";
}

int natural_batch_lanes() {
  // Measured on g2 (docs/validation.md, "Performance"): 4 lanes beat 8 and 16 with AVX-512 and with AVX2,
  // as the lanes share the divider and the per-lane sin/cos calls, not the vector width.
  return 4;
}

namespace {
std::vector<BatchCaseResult> simulate_batch_threads(std::span<const SimulationCase> cases, const BatchOptions& options,
                                                    int lanes, int threads) {
  const std::size_t block = 8 * static_cast<std::size_t>(lanes);
  std::vector<BatchCaseResult> results(cases.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::exception_ptr> failure(threads);
  auto work = [&](int t) {
    try {
      for (std::size_t first; (first = next.fetch_add(block)) < cases.size();) {
        const std::size_t count = std::min(block, cases.size() - first);
        BatchOptions mine = options;
        mine.threads = 1;
        // The callbacks see the cases' own indices.
        if (options.keep_running)
          mine.keep_running = [&, first](std::size_t i, const IntervalRow& row) { return options.keep_running(first + i, row); };
        if (options.on_case_done)
          mine.on_case_done = [&, first](std::size_t i, const BatchCaseResult& r) { options.on_case_done(first + i, r); };
        std::vector<BatchCaseResult> part = simulate_batch(cases.subspan(first, count), mine);
        for (std::size_t i = 0; i < count; ++i) results[first + i] = std::move(part[i]);
      }
    } catch (...) {
      failure[t] = std::current_exception();
      next = cases.size();  // the others stop at their next block
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
  for (const auto& f : failure)
    if (f) std::rethrow_exception(f);  // an interrupt (or a logic error), not a case's error
  return results;
}
}  // namespace

bool BatchOptions::IsValid(std::string* why) const {
  std::string problem;
  if (lanes != 0 && lanes != 1 && lanes != 2 && lanes != 4 && lanes != 8 && lanes != 16)
    problem = "batch lanes = " + std::to_string(lanes) + ": must be 0, 1, 2, 4, 8 or 16";
  else if (threads < 0 || threads > 4096)
    problem = "batch threads = " + std::to_string(threads) + ": must be 0 (all cores) or 1..4096";
  if (why && !problem.empty()) *why = problem;
  return problem.empty();
}

std::vector<BatchCaseResult> simulate_batch(std::span<const SimulationCase> cases, const BatchOptions& options) {
  if (std::string why; !options.IsValid(&why)) throw InputError(why);
  const int lanes = options.lanes == 0 ? natural_batch_lanes() : options.lanes;
  const int threads = options.threads == 0 ? static_cast<int>(std::max(1u, std::thread::hardware_concurrency()))
                                           : options.threads;
  if (threads > 1 && cases.size() > 1) return simulate_batch_threads(cases, options, lanes, threads);
  std::vector<BatchCaseResult> results(cases.size());
  // Streams of compatible cases, in the order of their first case.
  std::vector<Stream> streams;
  for (std::size_t i = 0; i < cases.size(); ++i) {
    Stream* home = nullptr;
    for (Stream& s : streams)
      if (batch_compatible(cases[s.members.front()], cases[i])) {
        home = &s;
        break;
      }
    if (!home) {
      streams.push_back(Stream{cases, {}, &options, &results});
      home = &streams.back();
    }
    home->members.push_back(i);
  }
  for (const Stream& s : streams) {
    // Lanes 0: the natural width, or the fewest lanes that hold a smaller stream at once.
    int stream_lanes = lanes;
    if (options.lanes == 0) {
      stream_lanes = 1;
      while (stream_lanes < lanes && stream_lanes < static_cast<int>(s.members.size())) stream_lanes *= 2;
    }
    switch (stream_lanes) {
      case 1: run_stream_1(s); break;
      case 2: run_stream_2(s); break;
      case 4: run_stream_4(s); break;
      case 8: run_stream_8(s); break;
      default: run_stream_16(s); break;
    }
  }
  return results;
}

}  // namespace amcd
