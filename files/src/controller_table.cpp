#include "amcd/files/controller_table.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "amcd/files/input_files.hpp"

namespace amcd::files {

namespace {

using blocks::BlockDescription;
using blocks::BlockKind;
using blocks::ControllerDescription;
using blocks::LoopDescription;

std::string where(const std::string& source, const toml::node& node, const std::string& key) {
  std::ostringstream s;
  s << source << ":" << node.source().begin.line << ": key '" << key << "'";
  return s.str();
}

std::optional<double> number_of(const toml::node& n) {
  if (const auto* f = n.as_floating_point()) return f->get();
  if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
  return std::nullopt;
}

std::string known_blocks() {
  std::string s;
  for (BlockKind k : {BlockKind::kPd, BlockKind::kPid, BlockKind::kLeadLag, BlockKind::kNotch, BlockKind::kLowPass,
                      BlockKind::kSynchronous, BlockKind::kZeroPower})
    s += (s.empty() ? "" : ", ") + std::string(blocks::block_kind_name(k));
  return s;
}

std::string known_fields(BlockKind kind) {
  std::string s = "type, name, parallel";
  for (const blocks::BlockField& f : blocks::block_fields(kind)) s += std::string(", ") + f.name;
  if (kind == BlockKind::kPid) s += ", anti_windup";
  if (kind == BlockKind::kLowPass) s += ", order";
  if (kind == BlockKind::kSynchronous) s += ", target";
  return s;
}

const blocks::BlockField* find_field(BlockKind kind, const std::string& name) {
  for (const blocks::BlockField& f : blocks::block_fields(kind))
    if (name == f.name) return &f;
  return nullptr;
}

struct Reader {
  const std::string& source;
  const SimulationCase& c;
  blocks::BlockCheckContext check;

  /// Sets one numeric field of `b` from the file (file units).
  void set_number(BlockDescription& b, const std::string& key, const toml::node& node, const std::string& at) const {
    const blocks::BlockField* f = find_field(b.kind, key);
    if (!f)
      throw FileError(where(source, node, at) + ": unknown key for a " + blocks::block_kind_name(b.kind) +
                       " block (known keys: " + known_fields(b.kind) + ")");
    if (const toml::table* t = node.as_table()) {
      const toml::node* points = t->get("schedule");
      if (!points || t->size() != 1)
        throw FileError(where(source, node, at) + ": a table here is a speed schedule, { schedule = [[rpm, value], ...] }");
      b.schedules.erase(std::remove_if(b.schedules.begin(), b.schedules.end(),
                                       [&](const blocks::FieldSchedule& q) { return q.field == key; }),
                        b.schedules.end());
      b.schedules.push_back(schedule(key, *points, at + ".schedule", f->unit));
      f->set(b, b.schedules.back().at(std::abs(c.run.rpm_initial)));  // the value a run starts with
      return;
    }
    const std::optional<double> v = number_of(node);
    if (!v) throw FileError(where(source, node, at) + ": must be a number, " + f->unit + " (or { schedule = [[rpm, value], ...] })");
    f->set(b, *v);
    b.schedules.erase(std::remove_if(b.schedules.begin(), b.schedules.end(),
                                     [&](const blocks::FieldSchedule& q) { return q.field == key; }),
                      b.schedules.end());
  }

  /// A field's speed schedule [[rpm, value], ...]: finite pairs, rpm strictly rising, covering the
  /// run's speeds |rpm_initial| .. |rpm_final|.
  blocks::FieldSchedule schedule(const std::string& field, const toml::node& node, const std::string& at,
                                 const char* unit) const {
    const auto* list = node.as_array();
    if (!list || list->empty() || list->size() > static_cast<std::size_t>(blocks::kMaxSchedulePoints))
      throw FileError(where(source, node, at) + ": must be an array of 1 to " + std::to_string(blocks::kMaxSchedulePoints) +
                       " [rpm, value] pairs (value in " + unit + ")");
    blocks::FieldSchedule q;
    q.field = field;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string item_at = at + "[" + std::to_string(i + 1) + "]";
      const auto* pair = (*list)[i].as_array();
      std::optional<double> rpm, value;
      if (pair && pair->size() == 2) rpm = number_of((*pair)[0]), value = number_of((*pair)[1]);
      if (!rpm || !value) throw FileError(where(source, (*list)[i], item_at) + ": must be a pair [rpm, value]");
      if (!std::isfinite(*rpm) || !std::isfinite(*value))
        throw FileError(where(source, (*list)[i], item_at) + ": rpm and value must be finite");
      if (!q.points.empty() && !(*rpm > q.points.back()[0]))
        throw FileError(where(source, (*list)[i], item_at) + ": rpm must rise strictly (" +
                         (std::ostringstream() << q.points.back()[0] << " then " << *rpm).str() + ")");
      q.points.push_back({*rpm, *value});
    }
    const double low = std::min(std::abs(c.run.rpm_initial), std::abs(c.run.rpm_final));
    const double high = std::max(std::abs(c.run.rpm_initial), std::abs(c.run.rpm_final));
    if (q.points.front()[0] > low || q.points.back()[0] < high)
      throw FileError(where(source, node, at) + ": covers " +
                       (std::ostringstream() << q.points.front()[0] << " to " << q.points.back()[0]).str() +
                       " rpm, not the run's speeds " + (std::ostringstream() << low << " to " << high).str() + " rpm");
    return q;
  }

  /// The block's kind, from its type key.
  BlockKind block_kind(const toml::table& t, const std::string& at) const {
    const toml::node* type = t.get("type");
    if (!type) throw FileError(where(source, t, at) + ": a block needs type = one of " + known_blocks());
    const auto* type_name = type->as_string();
    if (!type_name) throw FileError(where(source, *type, at + ".type") + ": must be a string, one of " + known_blocks());
    const std::optional<BlockKind> kind = blocks::block_kind_from_name(type_name->get());
    if (!kind)
      throw FileError(where(source, *type, at + ".type") + ": unknown block '" + type_name->get() +
                       "' (known blocks: " + known_blocks() + ")");
    return *kind;
  }

  /// A block of `kind` with the defaults from the case: the PD gains of the group, the warp's harmonic.
  BlockDescription with_case_defaults(BlockKind kind, int group) const {
    BlockDescription b;
    b.kind = kind;
    const ControllerParameters& k = c.controller;
    const double kp = group == 0 ? k.axial_position_gain : k.radial_position_gain;
    const double kd = group == 0 ? k.axial_rate_gain : k.radial_rate_gain;
    b.pd = {kp, kd};
    b.pid.kp = kp;
    b.pid.kd = kd;
    b.kp_from_case = b.kd_from_case = true;  // until the table gives them (BlockField::set clears)
    b.synchronous.harmonic = group == 0 ? 2.0 : 3.0;
    return b;
  }

  /// The synchronous block's target, read before the other keys (their meaning depends on it).
  void read_target(BlockDescription& b, const toml::table& t, const std::string& at) const {
    const toml::node* n = t.get("target");
    if (!n) return;
    const auto* s = n->as_string();
    const std::string v = s ? s->get() : "";
    if (b.kind != BlockKind::kSynchronous)
      throw FileError(where(source, *n, at + ".target") + ": only a synchronous block has a target");
    if (v == "gap_error") {
      b.synchronous.target = blocks::SynchronousTarget::kGapError;
    } else if (v == "current") {
      b.synchronous.target = blocks::SynchronousTarget::kCurrent;
      b.synchronous.max_amplitude = 0.01 / kInchesPerFoot;  // 0.01 in
    } else {
      throw FileError(where(source, *n, at + ".target") + ": must be \"gap_error\" or \"current\"");
    }
  }

  /// One key of a block table other than type and target.
  void read_key(BlockDescription& b, const std::string& key, const toml::node& node, const std::string& key_at) const {
    if (key == "name") {
      const auto* s = node.as_string();
      if (!s || s->get().empty() || s->get().find('.') != std::string::npos)
        throw FileError(where(source, node, key_at) + ": must be a nonempty string without '.'");
      b.name = s->get();
    } else if (key == "parallel") {
      const auto* v = node.as_boolean();
      if (!v) throw FileError(where(source, node, key_at) + ": must be a boolean (true or false)");
      b.parallel = v->get();
    } else if (key == "anti_windup" && b.kind == BlockKind::kPid) {
      const auto* s = node.as_string();
      const std::string v = s ? s->get() : "";
      if (v == "clamping")
        b.pid.anti_windup = blocks::AntiWindup::kClamping;
      else if (v == "back_calculation")
        b.pid.anti_windup = blocks::AntiWindup::kBackCalculation;
      else
        throw FileError(where(source, node, key_at) + ": must be \"clamping\" or \"back_calculation\"");
    } else if (key == "order" && b.kind == BlockKind::kLowPass) {
      const auto* i = node.as_integer();
      if (!i || (i->get() != 1 && i->get() != 2)) throw FileError(where(source, node, key_at) + ": must be 1 or 2");
      b.low_pass.order = static_cast<int>(i->get());
    } else {
      set_number(b, key, node, key_at);
    }
  }

  /// A notch's centre: a fixed frequency (Hz) or a spin harmonic (n x rev), not both.
  void read_notch_centre(BlockDescription& b, const toml::table& t, const std::string& at) const {
    const bool has_frequency = t.get("frequency") != nullptr, has_harmonic = t.get("harmonic") != nullptr;
    if (has_frequency && has_harmonic)
      throw FileError(where(source, t, at) + ": a notch takes frequency (fixed, Hz) or harmonic (n x rev), not both");
    if (has_harmonic) b.notch.centre = blocks::NotchCentre::kSpinHarmonic;
  }

  /// A zero_power block: in an axial loop, with the magnets' bias, its set points inside the nominal gap.
  void check_zero_power(const BlockDescription& b, const toml::table& t, const std::string& at, int group) const {
    const toml::node& type = *t.get("type");
    if (group != 0)
      throw FileError(where(source, type, at + ".type") + ": zero_power belongs to an axial loop (radial loops have no set point)");
    if (!(c.plant.bearing.bias_current > 0.0))
      throw FileError(where(source, type, at + ".type") +
                       ": zero_power needs the permanent magnets' bias (bias_current = " +
                       (std::ostringstream() << c.plant.bearing.bias_current).str() +
                       " A): without it no gap carries the rim at zero current");
    const double limit = c.plant.bearing.nominal_gap;
    for (const char* field : {"set_point_min", "set_point_max"}) {
      const double v = std::string(field) == "set_point_min" ? b.zero_power.set_point_min : b.zero_power.set_point_max;
      if (!(std::abs(v) < limit)) {
        const toml::node* n = t.get(field);
        std::ostringstream m;
        m << ": " << v * kInchesPerFoot << " in must lie inside the nominal gap, -" << limit * kInchesPerFoot << " to "
          << limit * kInchesPerFoot << " in";
        throw FileError(where(source, n ? *n : t, at + "." + field) + m.str());
      }
    }
  }

  /// One block table of a block list; `group` 0 axial, 1 radial.
  BlockDescription block(const toml::table& t, const std::string& at, int group) const {
    BlockDescription b = with_case_defaults(block_kind(t, at), group);
    read_target(b, t, at);
    for (auto&& [key_view, node] : t) {
      const std::string key(key_view.str());
      if (key == "type" || key == "target") continue;
      read_key(b, key, node, at + "." + key);
    }
    if (b.kind == BlockKind::kNotch) read_notch_centre(b, t, at);
    if (b.kind == BlockKind::kSynchronous && !t.get("gain"))
      throw FileError(where(source, t, at) + ": a synchronous block needs its adaptation gain (gain = ..., "
                       "A/(ft*s) for target \"gap_error\", 1/s for \"current\")");
    if (b.kind == BlockKind::kZeroPower) check_zero_power(b, t, at, group);
    validate(b, t, at);
    return b;
  }

  /// IsValid on the block; the message points at the line of the field it names.
  void validate(const BlockDescription& b, const toml::table& t, const std::string& at) const {
    std::string why;
    if (blocks::IsValid(b, check, &why)) return;
    const std::string prefix = b.display_name() + ".";
    const toml::node* at_node = &t;
    std::string key = at;
    if (why.rfind(prefix, 0) == 0) {
      const std::string rest = why.substr(prefix.size());
      const std::string field = rest.substr(0, rest.find_first_of(" :,"));
      if (const toml::node* n = t.get(field)) {
        at_node = n;
        key = at + "." + field;
      }
    }
    throw FileError(where(source, *at_node, key) + ": " + why);
  }

  std::vector<BlockDescription> block_list(const toml::node& node, const std::string& at, int group) const {
    const auto* list = node.as_array();
    if (!list || list->empty())
      throw FileError(where(source, node, at) + ": must be a nonempty array of block tables ([[" + at + "]])");
    std::vector<BlockDescription> out;
    for (std::size_t i = 0; i < list->size(); ++i) {
      const std::string item_at = at + "[" + std::to_string(i + 1) + "]";
      const auto* t = (*list)[i].as_table();
      if (!t) throw FileError(where(source, (*list)[i], item_at) + ": must be a table (type = ..., ...)");
      out.push_back(block(*t, item_at, group));
    }
    // Unnamed blocks of one kind: the second is KIND2, the third KIND3 (the by-name prefix).
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (!out[i].name.empty()) continue;
      int count = 1;
      for (std::size_t j = 0; j < i; ++j)
        if (out[j].kind == out[i].kind) ++count;
      if (count > 1) out[i].name = std::string(blocks::block_kind_name(out[i].kind)) + std::to_string(count);
    }
    if (out.front().parallel) {
      const auto* t = (*list)[0].as_table();
      throw FileError(where(source, t->get("parallel") ? *t->get("parallel") : (*list)[0], at + "[1].parallel") +
                       ": the first block has no block before it to run in parallel with");
    }
    return out;
  }

  void check_loop(const LoopDescription& loop, const toml::node& node, const std::string& at) const {
    std::string why;
    if (!loop.IsValid(check, &why)) throw FileError(where(source, node, at) + ": " + why);
  }
};

const char* const kStations[3] = {"A", "B", "C"};

}  // namespace

namespace {

/// A loop's table ([controller.GROUP.A] or a modal chain's): a new block list, or field overrides
/// BLOCK = { FIELD = value } of the blocks it has.
void read_loop_table(const Reader& r, const toml::table& loop_table, const std::string& at, int group,
                     LoopDescription& loop) {
  const std::string& source = r.source;
  if (const toml::node* list = loop_table.get("block")) loop.blocks = r.block_list(*list, at + ".block", group);
  for (auto&& [name_view, fields] : loop_table) {
    const std::string name(name_view.str());
    if (name == "block") continue;
    const std::string name_at = at + "." + name;
    auto found = std::find_if(loop.blocks.begin(), loop.blocks.end(),
                              [&](const BlockDescription& b) { return b.display_name() == name; });
    if (found == loop.blocks.end()) {
      std::string names;
      for (const BlockDescription& b : loop.blocks) names += (names.empty() ? "" : ", ") + b.display_name();
      throw FileError(where(source, fields, name_at) + ": no block of that name in this loop (blocks: " + names +
                       "; a new list is [[" + at + ".block]])");
    }
    const toml::table* ft = fields.as_table();
    if (!ft) throw FileError(where(source, fields, name_at) + ": must be a table of the block's fields");
    for (auto&& [field_view, value] : *ft)
      r.set_number(*found, std::string(field_view.str()), value, name_at + "." + std::string(field_view.str()));
    r.validate(*found, *ft, name_at);
  }
  r.check_loop(loop, loop_table, at);
}

/// The modal cross feedback's table: gain (A*s^2/ft), sign (+1 or -1).
blocks::CrossFeedbackParameters read_cross_feedback(const Reader& r, const toml::node& node, const std::string& at) {
  const toml::table* t = node.as_table();
  if (!t) throw FileError(where(r.source, node, at) + ": must be a table (gain = A*s^2/ft, sign = +1 or -1)");
  blocks::CrossFeedbackParameters q;
  if (!t->get("gain")) throw FileError(where(r.source, node, at) + ": needs gain = ... (A*s^2/ft)");
  for (auto&& [key_view, value] : *t) {
    const std::string key(key_view.str());
    const std::optional<double> v = number_of(value);
    if (key != "gain" && key != "sign")
      throw FileError(where(r.source, value, at + "." + key) + ": unknown key (known keys: gain, sign)");
    if (!v) throw FileError(where(r.source, value, at + "." + key) + ": must be a number");
    if (key == "gain" && !(std::isfinite(*v) && *v >= 0.0))
      throw FileError(where(r.source, value, at + "." + key) + ": must be a finite number >= 0 A*s^2/ft");
    if (key == "sign" && *v != 1.0 && *v != -1.0)
      throw FileError(where(r.source, value, at + "." + key) + ": must be +1 or -1");
    (key == "gain" ? q.gain : q.sign) = *v;
  }
  return q;
}

/// [controller.axial.modal]: a block list for every chain, each chain's table, the cross feedback.
void read_modal(const Reader& r, const toml::node& node, const std::string& at, ControllerDescription& out) {
  const toml::table* t = node.as_table();
  if (!t) throw FileError(where(r.source, node, at) + ": must be a table (translation, tilt_x, tilt_y, cross_feedback)");
  out.axial_modal = true;
  std::vector<BlockDescription> every = out.loops[0].blocks;
  if (const toml::node* list = t->get("block")) every = r.block_list(*list, at + ".block", 0);
  for (int m = 0; m < blocks::kModes; ++m) out.loops[m].blocks = every;
  for (auto&& [key_view, sub] : *t) {
    const std::string key(key_view.str());
    if (key == "block") continue;
    if (key == "cross_feedback") {
      out.cross_feedback = read_cross_feedback(r, sub, at + "." + key);
      continue;
    }
    int mode = -1;
    for (int m = 0; m < blocks::kModes; ++m)
      if (key == blocks::mode_name(m)) mode = m;
    if (mode < 0)
      throw FileError(where(r.source, sub, at + "." + key) +
                       ": unknown key (known keys: block, translation, tilt_x, tilt_y, cross_feedback)");
    const toml::table* chain = sub.as_table();
    if (!chain) throw FileError(where(r.source, sub, at + "." + key) + ": must be a table (one mode's chain)");
    read_loop_table(r, *chain, at + "." + key, 0, out.loops[mode]);
  }
  for (int m = 0; m < blocks::kModes; ++m) r.check_loop(out.loops[m], node, at + "." + blocks::mode_name(m));
}

/// [controller.axial] or [controller.radial]: the group's list, its stations' tables (or modal).
void read_group(const Reader& r, const toml::table& t, const toml::node& node, const std::string& at, int group,
                ControllerDescription& out) {
  std::vector<BlockDescription> group_blocks = out.loops[group * 3].blocks;
  if (const toml::node* list = t.get("block")) group_blocks = r.block_list(*list, at + ".block", group);
  for (int st = 0; st < 3; ++st) out.loops[group * 3 + st].blocks = group_blocks;
  const toml::node* modal = t.get("modal");
  if (modal && group != 0)
    throw FileError(where(r.source, *modal, at + ".modal") + ": modal control is of the axial loops");
  if (modal && t.get("block"))
    throw FileError(where(r.source, *modal, at + ".modal") +
                     ": give the axial loops either station blocks ([[" + at + ".block]]) or modal chains, not both");
  for (auto&& [sub_view, sub] : t) {
    const std::string sub_key(sub_view.str());
    if (sub_key == "block" || sub_key == "modal") continue;
    const std::string sub_at = at + "." + sub_key;
    int station = -1;
    for (int st = 0; st < 3; ++st)
      if (sub_key == kStations[st]) station = st;
    if (station < 0)
      throw FileError(where(r.source, sub, sub_at) + ": unknown key (known keys: block, A, B, C" +
                       (group == 0 ? ", modal)" : ")"));
    if (modal) throw FileError(where(r.source, sub, sub_at) + ": a modal controller has no station loops");
    const toml::table* loop_table = sub.as_table();
    if (!loop_table) throw FileError(where(r.source, sub, sub_at) + ": must be a table (one station's loop)");
    read_loop_table(r, *loop_table, sub_at, group, out.loops[group * 3 + station]);
  }
  if (modal) read_modal(r, *modal, at + ".modal", out);
  else
    for (int st = 0; st < 3; ++st) r.check_loop(out.loops[group * 3 + st], node, at);
}

}  // namespace

std::optional<ControllerDescription> read_controller_table(const toml::table& case_table, const std::string& source,
                                                           const SimulationCase& c) {
  const toml::node* root = case_table.get("controller");
  if (!root) return std::nullopt;
  const toml::table* controller = root->as_table();
  if (!controller) throw FileError(where(source, *root, "controller") + ": must be a table ([controller.axial], [controller.radial])");
  Reader r{source, c, {c.run.time_step, std::max(std::abs(c.run.rpm_initial), std::abs(c.run.rpm_final)) / 60.0}};
  if (!(c.run.time_step > 0.0)) throw FileError(source + ": controller tables need dt > 0");
  ControllerDescription out = ControllerDescription::listing(c.controller.axial_position_gain, c.controller.axial_rate_gain,
                                                             c.controller.radial_position_gain, c.controller.radial_rate_gain);
  for (auto&& [key_view, node] : *controller) {
    const std::string key(key_view.str());
    const std::string at = "controller." + key;
    int group;
    if (key == "axial")
      group = 0;
    else if (key == "radial")
      group = 1;
    else
      throw FileError(where(source, node, at) + ": unknown key (known keys: axial, radial)");
    const toml::table* t = node.as_table();
    if (!t) throw FileError(where(source, node, at) + ": must be a table");
    read_group(r, *t, node, at, group, out);
  }
  std::string why;
  if (!out.IsValid(r.check, &why)) throw FileError(where(source, *root, "controller") + ": " + why);
  return out;
}

std::optional<ControllerDescription> read_controller_text(const std::string& text, const std::string& source,
                                                          const SimulationCase& c) {
  const toml::table table = parse_toml_text(text, source);
  for (auto&& [key, node] : table)
    if (key.str() != "controller")
      throw FileError(where(source, node, std::string(key.str())) +
                       ": only [controller.axial] / [controller.radial] tables belong here (set case keys on the case)");
  return read_controller_table(table, source, c);
}

std::optional<ControllerDescription> read_controller_file(const std::string& path, const SimulationCase& c) {
  const toml::table table = parse_toml_input(path, "--config");
  return read_controller_table(table, path, c);
}

}  // namespace amcd::files
