// The META section: SequenceInfo as JSON (docs/FORMAT.md, "META"). JSON because the metadata is
// small, grows new fields, and should be readable with `strings x.fvol`; nlohmann's number output
// round-trips doubles exactly, so the binary sections are not needed for exactness here.
#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "funcvol/core/error.h"
#include "funcvol/core/size_limits.h"
#include "funcvol/io/container.h"
#include "funcvol/io/container_format.h"

namespace funcvol::container {
namespace {

using nlohmann::json;

json to_json(Vec3 v) { return json::array({v.x, v.y, v.z}); }

// Reads fields with the path of each ("settings.gof") in its message. Unknown keys are ignored so
// that a later writer may add fields without a format version bump; missing ones are errors.
class Fields {
 public:
  explicit Fields(const std::string& context) : context_(context) {}

  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw Error(fmt::format("{}: {} {}", context_, path, problem));
  }
  const json& member(const json& object, const char* key, const std::string& path) const {
    if (!object.is_object()) fail(path, "must be a JSON object");
    auto it = object.find(key);
    if (it == object.end()) fail(join(path, key), "is missing");
    return *it;
  }
  double number(const json& object, const char* key, const std::string& path) const {
    const json& v = member(object, key, path);
    if (!v.is_number()) fail(join(path, key), "must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) fail(join(path, key), "must be finite");
    return d;
  }
  std::int64_t integer(const json& object, const char* key, const std::string& path,
                       std::int64_t lo, std::int64_t hi) const {
    const json& v = member(object, key, path);
    // Checked in the type JSON parsed it as: get<int64_t> on a large unsigned would wrap.
    bool ok = v.is_number_unsigned()  ? v.get<std::uint64_t>() <= std::uint64_t(hi)
              : v.is_number_integer() ? v.get<std::int64_t>() >= lo && v.get<std::int64_t>() <= hi
                                      : false;
    if (!ok) fail(join(path, key), fmt::format("must be an integer in [{}, {}]", lo, hi));
    return v.get<std::int64_t>();
  }
  std::uint64_t unsigned64(const json& object, const char* key, const std::string& path) const {
    const json& v = member(object, key, path);
    if (!v.is_number_unsigned()) fail(join(path, key), "must be a non-negative integer");
    return v.get<std::uint64_t>();
  }
  std::string string(const json& object, const char* key, const std::string& path) const {
    const json& v = member(object, key, path);
    if (!v.is_string()) fail(join(path, key), "must be a string");
    return v.get<std::string>();
  }
  Vec3 vec3(const json& object, const char* key, const std::string& path) const {
    const json& v = member(object, key, path);
    const std::string p = join(path, key);
    if (!v.is_array() || v.size() != 3) fail(p, "must be an array of 3 numbers");
    Vec3 out;
    for (int a = 0; a < 3; ++a) {
      const json& c = v[static_cast<std::size_t>(a)];
      if (!c.is_number() || !std::isfinite(c.get<double>())) fail(p, "must hold finite numbers");
      out[a] = c.get<double>();
    }
    return out;
  }
  static std::string join(const std::string& path, const char* key) {
    return path.empty() ? key : path + "." + key;
  }

 private:
  const std::string& context_;
};

template <NamedEnum Enum>
Enum parse_enum(const Fields& fields, const json& settings, const char* key) {
  const std::string text = fields.string(settings, key, "settings");
  if (const auto e = enum_from_string<Enum>(text)) return *e;
  fields.fail(fmt::format("settings.{}", key),
              fmt::format("is \"{}\", not {}", text, enum_choices<Enum>()));
}

}  // namespace

std::vector<std::uint8_t> encode_meta(const SequenceInfo& info) {
  const EncoderSettings& s = info.settings;
  json grids = json::array();
  for (const Grid& g : info.grids)
    grids.push_back(
        {{"dims", g.dims}, {"origin", to_json(g.origin)}, {"spacing", to_json(g.spacing)}});
  json j = {
      {"domain", {{"origin", to_json(info.domain.origin)}, {"scale", info.domain.scale}}},
      {"world_bounds",
       {{"lo", to_json(info.world_bounds.lo)}, {"hi", to_json(info.world_bounds.hi)}}},
      {"settings",
       {{"e_th", s.e_th},
        {"normalize", to_string(s.normalize)},
        {"norm", to_string(s.norm)},
        {"pframe_norm", to_string(s.pframe_norm)},
        {"alpha", s.alpha},
        {"gof", s.gof},
        {"temporal", to_string(s.temporal)},
        {"cutoff", s.cutoff},
        {"max_functions", s.max_functions}}},
      {"source", info.source},
      {"field", info.field},
      {"input_bytes", info.input_bytes},
      {"points_per_step", info.points_per_step},
      {"grids", grids},
      {"program_version", info.program_version},
  };
  // Written only when used, so that files of the default encoder keep their bytes.
  if (s.coarse_levels != 0) j["settings"]["coarse_levels"] = s.coarse_levels;
  if (s.quant_budget > 0) j["settings"]["quant_budget"] = s.quant_budget;
  if (s.modes != Modes::Paper) j["settings"]["modes"] = to_string(s.modes);
  if (s.basis == Basis::Oriented) j["settings"]["basis"] = to_string(s.basis);
  if (s.abs_error > 0) j["settings"]["abs_error"] = s.abs_error;
  if (info.domain.weighted()) j["domain"]["axis_scale"] = to_json(info.domain.axis_scale);
  // Compact, and keys sorted (nlohmann's default object), so equal infos give equal bytes.
  std::string text = j.dump(-1, ' ', false, json::error_handler_t::replace);
  return {text.begin(), text.end()};
}

SequenceInfo decode_meta(std::span<const std::uint8_t> payload, const std::string& context) {
  json j;
  try {
    j = json::parse(payload.begin(), payload.end());
  } catch (const json::exception& e) {
    throw Error(context + ": not valid JSON (" + e.what() + ")");
  }
  Fields f(context);
  if (!j.is_object()) f.fail("metadata", "must be a JSON object");
  constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
  constexpr std::int64_t kU32Max = std::numeric_limits<std::uint32_t>::max();

  SequenceInfo info;
  const json& domain = f.member(j, "domain", "");
  info.domain.origin = f.vec3(domain, "origin", "domain");
  info.domain.scale = f.number(domain, "scale", "domain");
  if (!(info.domain.scale > 0)) f.fail("domain.scale", "must be > 0");
  if (domain.contains("axis_scale")) {
    info.domain.axis_scale = f.vec3(domain, "axis_scale", "domain");
    for (int a = 0; a < 3; ++a)
      if (!(info.domain.axis_scale[a] > 0))
        f.fail("domain.axis_scale", "must be > 0 on every axis");
  }
  const json& bounds = f.member(j, "world_bounds", "");
  info.world_bounds.lo = f.vec3(bounds, "lo", "world_bounds");
  info.world_bounds.hi = f.vec3(bounds, "hi", "world_bounds");

  const json& s = f.member(j, "settings", "");
  EncoderSettings& e = info.settings;
  e.e_th = f.number(s, "e_th", "settings");
  e.normalize = parse_enum<Normalize>(f, s, "normalize");
  e.norm = parse_enum<Norm>(f, s, "norm");
  e.pframe_norm = parse_enum<Norm>(f, s, "pframe_norm");
  e.alpha = f.number(s, "alpha", "settings");
  e.gof = static_cast<int>(f.integer(s, "gof", "settings", -kIntMax - 1, kIntMax));
  e.temporal = parse_enum<Temporal>(f, s, "temporal");
  e.cutoff = f.number(s, "cutoff", "settings");
  e.max_functions =
      static_cast<std::uint32_t>(f.integer(s, "max_functions", "settings", 0, kU32Max));
  e.quant_budget = 0;  // optional: absent (versions 1 and 2) means unquantised
  if (s.contains("quant_budget")) {
    e.quant_budget = f.number(s, "quant_budget", "settings");
    if (!(e.quant_budget > 0 && e.quant_budget <= 1))
      f.fail("settings.quant_budget", "must be in (0, 1] when present");
  }
  if (s.contains("coarse_levels"))  // optional: absent means 0
    e.coarse_levels = static_cast<int>(f.integer(s, "coarse_levels", "settings", 0, 6));
  if (s.contains("basis")) e.basis = parse_enum<Basis>(f, s, "basis");  // absent: axis-aligned
  if (s.contains("abs_error")) {  // optional: absent means no absolute bound
    e.abs_error = f.number(s, "abs_error", "settings");
    if (!(e.abs_error > 0)) f.fail("settings.abs_error", "must be > 0 when present");
  }
  if (!(e.e_th >= 0) || (e.e_th == 0 && e.abs_error == 0))
    f.fail("settings.e_th", "must be ≥ 0, and 0 only with settings.abs_error");
  e.modes = Modes::Paper;  // absent: the paper's rules (files before version 4)
  if (s.contains("modes")) e.modes = parse_enum<Modes>(f, s, "modes");

  info.source = f.string(j, "source", "");
  info.field = f.string(j, "field", "");
  info.input_bytes = f.unsigned64(j, "input_bytes", "");
  info.points_per_step = f.unsigned64(j, "points_per_step", "");
  const json& grids = f.member(j, "grids", "");
  if (!grids.is_array()) f.fail("grids", "must be an array");
  for (std::size_t i = 0; i < grids.size(); ++i) {
    const std::string path = fmt::format("grids[{}]", i);
    const json& g = grids[i];
    const json& dims = f.member(g, "dims", path);
    if (!dims.is_array() || dims.size() != 3)
      f.fail(path + ".dims", "must be an array of 3 integers");
    Grid grid;
    for (int a = 0; a < 3; ++a) {
      const json& d = dims[static_cast<std::size_t>(a)];
      if (!d.is_number_unsigned() || d.get<std::uint64_t>() > std::uint64_t(kIntMax))
        f.fail(path + ".dims", "must hold integers in [0, 2147483647]");
      grid.dims[static_cast<std::size_t>(a)] = static_cast<int>(d.get<std::uint64_t>());
    }
    // Each dimension fits an int, their product need not: a wrapped node count would size
    // every grid that decoders lay out from it.
    std::optional<std::uint64_t> nodes = 1;
    for (int d : grid.dims) nodes = nodes ? checked_mul(*nodes, std::uint64_t(d)) : std::nullopt;
    if (!nodes) f.fail(path + ".dims", "node count overflows 64 bits");
    grid.origin = f.vec3(g, "origin", path);
    grid.spacing = f.vec3(g, "spacing", path);
    info.grids.push_back(grid);
  }
  info.program_version = f.string(j, "program_version", "");
  return info;
}

std::string info_problem(const SequenceInfo& info) {
  const EncoderSettings& s = info.settings;
  std::vector<std::pair<std::string, double>> values = {
      {"domain.scale", info.domain.scale},
      {"settings.e_th", s.e_th},
      {"settings.alpha", s.alpha},
      {"settings.cutoff", s.cutoff},
  };
  for (int a = 0; a < 3; ++a) {
    values.push_back({"domain.origin", info.domain.origin[a]});
    values.push_back({"domain.axis_scale", info.domain.axis_scale[a]});
    values.push_back({"world_bounds.lo", info.world_bounds.lo[a]});
    values.push_back({"world_bounds.hi", info.world_bounds.hi[a]});
    for (const Grid& g : info.grids) {
      values.push_back({"grids.origin", g.origin[a]});
      values.push_back({"grids.spacing", g.spacing[a]});
    }
  }
  // JSON has no NaN or infinity; nlohmann would write null and the reader would refuse the file.
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) return fmt::format("{} is {}, not a finite number", name, v);
  if (!(info.domain.scale > 0))
    return fmt::format("domain.scale is {}, must be > 0", info.domain.scale);
  for (int a = 0; a < 3; ++a)
    if (!(info.domain.axis_scale[a] > 0))
      return fmt::format("domain.axis_scale is {}, must be > 0 on every axis",
                         info.domain.axis_scale[a]);
  if (info.domain.weighted() && (s.quant_budget <= 0 || s.format_version == 3))
    return "domain.axis_scale needs format version 5 to 9 (a quantised layout), not " +
           std::to_string(format_version_for(s));
  if (s.format_version == 5 && !info.domain.weighted())
    return "format version 5 holds a weighted domain (domain.axis_scale) only";
  for (const Grid& g : info.grids)
    for (int d : g.dims)
      if (d < 0) return fmt::format("a grid dimension is {}, must be ≥ 0", d);
  auto unknown = [](auto e) { return name_of(e) == "?"; };
  if (unknown(s.normalize))
    return fmt::format("settings.normalize is {}, not {}", int(s.normalize),
                       enum_choices<Normalize>());
  if (unknown(s.norm) || unknown(s.pframe_norm))
    return fmt::format("settings.norm is {}, not {}", int(s.norm), enum_choices<Norm>());
  if (unknown(s.temporal))
    return fmt::format("settings.temporal is {}, not {}", int(s.temporal),
                       enum_choices<Temporal>());
  if (unknown(s.basis))
    return fmt::format("settings.basis is {}, not {}", int(s.basis), enum_choices<Basis>());
  if (!(s.quant_budget >= 0 && s.quant_budget <= 1))
    return fmt::format("settings.quant_budget is {}, not in [0, 1]", s.quant_budget);
  if (unknown(s.modes))
    return fmt::format("settings.modes is {}, not {}", int(s.modes), enum_choices<Modes>());
  if (s.format_version > kContainerFormatVersion)
    return fmt::format("format version {} is not one this build writes (1 to {})", s.format_version,
                       kContainerFormatVersion);
  if (s.format_version != 0) {
    if ((s.format_version >= 3) != (s.quant_budget > 0))
      return fmt::format("format version {} {} quantised functions (settings.quant_budget {})",
                         s.format_version, s.format_version >= 3 ? "needs" : "holds no",
                         s.quant_budget);
    if (s.format_version < 3 && (s.format_version == 2) != (s.basis == Basis::Oriented))
      return fmt::format("format version {} holds the {} basis only", s.format_version,
                         s.format_version == 2 ? "oriented" : "axis");
    if (s.format_version == 8 && s.basis != Basis::Oriented)
      return "format version 8 holds the oriented basis only";
  }
  return {};
}

}  // namespace funcvol::container
