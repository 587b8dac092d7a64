#include "case_state.hpp"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "amcd/model/case_parameters.hpp"
#include "amcd/model/controller_blocks.hpp"

namespace py = pybind11;

namespace amcd::python {

namespace {

using blocks::BlockDescription;
using blocks::BlockKind;

const char* const kGroups[2] = {"axial", "radial"};
const char* const kStations[3] = {"A", "B", "C"};

/// Shortest text that reads back as the same number, as TOML reads it (inf, -inf, nan).
std::string toml_number(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return describe_value(v);
}

/// Whether a block's field is written: gains that follow the case are left out, and a notch
/// has either its fixed frequency or its n x rev harmonic.
bool writes_field(const BlockDescription& b, const std::string& field) {
  if (b.kind == BlockKind::kPd || b.kind == BlockKind::kPid) {
    if (field == "kp") return !b.kp_from_case;
    if (field == "kd") return !b.kd_from_case;
  }
  if (b.kind == BlockKind::kNotch) {
    const bool spin = b.notch.centre == blocks::NotchCentre::kSpinHarmonic;
    if (field == "frequency") return !spin;
    if (field == "harmonic" || field == "min_frequency") return spin;
  }
  return true;
}

/// One block table: type, name, parallel, the kind's words, then its numeric fields.
std::string block_toml(const BlockDescription& b, const std::string& at) {
  std::string s = "[[" + at + ".block]]\ntype = \"" + blocks::block_kind_name(b.kind) + "\"\n";
  if (!b.name.empty()) s += "name = \"" + b.name + "\"\n";
  if (b.parallel) s += "parallel = true\n";
  if (b.kind == BlockKind::kSynchronous)
    s += std::string("target = \"") +
         (b.synchronous.target == blocks::SynchronousTarget::kCurrent ? "current" : "gap_error") + "\"\n";
  if (b.kind == BlockKind::kPid)
    s += std::string("anti_windup = \"") +
         (b.pid.anti_windup == blocks::AntiWindup::kBackCalculation ? "back_calculation" : "clamping") + "\"\n";
  if (b.kind == BlockKind::kLowPass) s += "order = " + std::to_string(b.low_pass.order) + "\n";
  for (const blocks::BlockField& f : blocks::block_fields(b.kind))
    if (writes_field(b, f.name)) s += std::string(f.name) + " = " + toml_number(f.get(b)) + "\n";
  return s;
}

std::string loop_toml(const blocks::LoopDescription& loop, const std::string& at) {
  std::string s = "[" + at + "]\n";
  for (const BlockDescription& b : loop.blocks) s += block_toml(b, at);
  return s;
}

// ------------------------------------------------------------------ exact state

template <class T>
py::bytes bytes_of(const T& value) {
  static_assert(std::is_trivially_copyable_v<T>);
  return py::bytes(reinterpret_cast<const char*>(&value), sizeof value);
}

template <class T>
void from_bytes(py::handle item, T& value, const char* what) {
  static_assert(std::is_trivially_copyable_v<T>);
  if (!py::isinstance<py::bytes>(item)) throw py::value_error(std::string("Case state: ") + what + " must be bytes");
  const std::string data = item.cast<std::string>();
  if (data.size() != sizeof value)
    throw py::value_error(std::string("Case state: ") + what + " has " + std::to_string(data.size()) +
                          " bytes, this build's " + std::to_string(sizeof value) + " (pickled by another build of amcd)");
  std::memcpy(&value, data.data(), sizeof value);
}

py::tuple block_state(const BlockDescription& b) {
  return py::make_tuple(static_cast<int>(b.kind), b.name, b.parallel, b.kp_from_case, b.kd_from_case, bytes_of(b.pd),
                        bytes_of(b.pid), bytes_of(b.lead_lag), bytes_of(b.notch), bytes_of(b.low_pass),
                        bytes_of(b.synchronous), bytes_of(b.zero_power));
}

BlockDescription block_from_state(py::handle item) {
  const py::tuple t = item.cast<py::tuple>();
  if (t.size() != 12) throw py::value_error("Case state: a block must be a 12-tuple");
  BlockDescription b;
  b.kind = static_cast<BlockKind>(t[0].cast<int>());
  b.name = t[1].cast<std::string>();
  b.parallel = t[2].cast<bool>();
  b.kp_from_case = t[3].cast<bool>();
  b.kd_from_case = t[4].cast<bool>();
  from_bytes(t[5], b.pd, "pd");
  from_bytes(t[6], b.pid, "pid");
  from_bytes(t[7], b.lead_lag, "lead_lag");
  from_bytes(t[8], b.notch, "notch");
  from_bytes(t[9], b.low_pass, "low_pass");
  from_bytes(t[10], b.synchronous, "synchronous");
  from_bytes(t[11], b.zero_power, "zero_power");
  return b;
}

constexpr int kStateVersion = 1;

}  // namespace

std::string controller_toml(const SimulationCase& c) {
  if (!c.controller_blocks) return "";
  const blocks::ControllerDescription& d = *c.controller_blocks;
  std::string s;
  for (int group = 0; group < 2; ++group) {
    const std::string at = std::string("controller.") + kGroups[group];
    std::string loops[3];
    for (int st = 0; st < 3; ++st) loops[st] = loop_toml(d.loops[group * 3 + st], at);
    if (loops[0] == loops[1] && loops[0] == loops[2]) {
      s += loops[0];
    } else {
      for (int st = 0; st < 3; ++st) s += loop_toml(d.loops[group * 3 + st], at + "." + kStations[st]);
    }
  }
  return s;
}

py::tuple case_state(const SimulationCase& c) {
  py::object blocks_state = py::none();
  if (c.controller_blocks) {
    py::list loops;
    for (const blocks::LoopDescription& loop : c.controller_blocks->loops) {
      py::list list;
      for (const BlockDescription& b : loop.blocks) list.append(block_state(b));
      loops.append(py::tuple(list));
    }
    blocks_state = py::tuple(loops);
  }
  return py::make_tuple(kStateVersion, bytes_of(c.plant), bytes_of(c.controller), bytes_of(c.run), blocks_state);
}

SimulationCase case_from_state(const py::tuple& state) {
  if (state.size() != 5 || !py::isinstance<py::int_>(state[0]) || state[0].cast<int>() != kStateVersion)
    throw py::value_error("Case state: not a state this build of amcd wrote");
  SimulationCase c;
  from_bytes(state[1], c.plant, "plant");
  from_bytes(state[2], c.controller, "controller");
  from_bytes(state[3], c.run, "run");
  if (!state[4].is_none()) {
    const py::tuple loops = state[4].cast<py::tuple>();
    if (loops.size() != static_cast<std::size_t>(blocks::kLoops)) throw py::value_error("Case state: six loops expected");
    blocks::ControllerDescription d;
    for (int k = 0; k < blocks::kLoops; ++k)
      for (py::handle item : loops[k].cast<py::tuple>()) d.loops[k].blocks.push_back(block_from_state(item));
    c.controller_blocks = std::move(d);
  }
  return c;
}

}  // namespace amcd::python
