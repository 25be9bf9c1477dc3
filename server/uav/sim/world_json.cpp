// World file loader (docs/worlds.md): JSON -> World with field-level error messages.
#include <cmath>
#include <fstream>
#include <initializer_list>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "uav/sim/world.hpp"

#include "common/text_position.hpp"

namespace g2u::sim {
namespace {

using nlohmann::json;

/// A fault at a field path; caught in parse_world and turned into WorldLoad::error.
struct FieldError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* type_name(const json& v) { return v.type_name(); }

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw FieldError(path.empty() ? what : path + ": " + what);
}

/// A JSON object being read at a path; rejects unknown keys so typos are caught.
class Obj {
 public:
  Obj(const json& j, std::string path, std::initializer_list<const char*> allowed)
      : j_(j), path_(std::move(path)) {
    if (!j_.is_object()) fail(path_, std::string("expected an object, got ") + type_name(j_));
    const std::set<std::string> ok(allowed.begin(), allowed.end());
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      if (!ok.count(it.key())) fail(sub(it.key()), "unknown field");
    }
  }
  [[noreturn]] void fail_at(const char* key, const std::string& what) const { fail(sub(key), what); }
  std::string sub(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  bool has(const char* key) const { return j_.contains(key); }
  const json& at(const char* key) const {
    if (!j_.contains(key)) fail(sub(key), "missing (required)");
    return j_.at(key);
  }
  double number(const char* key, std::optional<double> def = std::nullopt) const {
    if (!has(key)) {
      if (def) return *def;
      fail(sub(key), "missing (required)");
    }
    return as_number(j_.at(key), sub(key));
  }
  double positive(const char* key, std::optional<double> def = std::nullopt) const {
    const double v = number(key, def);
    if (!(v > 0.0)) fail(sub(key), "must be > 0, got " + fmt(v));
    return v;
  }
  std::string text(const char* key, const std::string& def) const {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_string()) fail(sub(key), std::string("expected a string, got ") + type_name(v));
    if (v.get<std::string>().empty()) fail(sub(key), "must not be empty");
    return v.get<std::string>();
  }
  /// [low, high] with low < high.
  std::pair<double, double> range(const char* key) const {
    const json& v = at(key);
    const std::string p = sub(key);
    if (!v.is_array() || v.size() != 2) fail(p, "expected [low, high] (an array of 2 numbers)");
    const double lo = as_number(v[0], p + "[0]"), hi = as_number(v[1], p + "[1]");
    if (!(lo < hi)) fail(p, "expected low < high, got [" + fmt(lo) + ", " + fmt(hi) + "]");
    return {lo, hi};
  }

  static double as_number(const json& v, const std::string& p) {
    if (!v.is_number()) fail(p, std::string("expected a number, got ") + type_name(v));
    const double d = v.get<double>();
    if (!std::isfinite(d)) fail(p, "must be finite");
    return d;
  }
  static std::string fmt(double v) {
    std::ostringstream os;
    os << v;
    return os.str();
  }

 private:
  const json& j_;
  std::string path_;
};

void read_bounds(const Obj& root, World& w) {
  if (!root.has("bounds")) return;
  const Obj b(root.at("bounds"), "bounds", {"north_m", "east_m", "ceiling_m"});
  const auto n = b.range("north_m");
  const auto e = b.range("east_m");
  const double ceiling = b.positive("ceiling_m", 50.0);
  w.bounds_min_ned_m = {n.first, e.first, -ceiling};
  w.bounds_max_ned_m = {n.second, e.second, 0.0};
}

void read_start(const Obj& root, World& w) {
  if (!root.has("start")) return;
  const Obj s(root.at("start"), "start", {"north_m", "east_m", "heading_deg"});
  w.start.pos_ned_m = {s.number("north_m", 0.0), s.number("east_m", 0.0), 0.0};
  w.start.heading_deg = s.number("heading_deg", 0.0);
  const Vec3 p = w.start.pos_ned_m;
  if (p.x < w.bounds_min_ned_m.x || p.x > w.bounds_max_ned_m.x || p.y < w.bounds_min_ned_m.y ||
      p.y > w.bounds_max_ned_m.y) {
    fail("start", "lies outside bounds");
  }
}

void read_wind(const Obj& root, World& w) {
  if (!root.has("wind")) return;
  const Obj o(root.at("wind"), "wind", {"speed_m_s", "from_deg", "gust_m_s", "gust_tau_s", "seed"});
  w.wind.speed_m_s = o.number("speed_m_s", 0.0);
  if (w.wind.speed_m_s < 0.0) fail("wind.speed_m_s", "must be >= 0");
  w.wind.from_deg = o.number("from_deg", 0.0);
  w.wind.gust_m_s = o.number("gust_m_s", 0.0);
  if (w.wind.gust_m_s < 0.0) fail("wind.gust_m_s", "must be >= 0");
  w.wind.gust_tau_s = o.positive("gust_tau_s", 2.0);
  if (o.has("seed")) {
    const json& s = o.at("seed");
    if (!s.is_number_unsigned() && !(s.is_number_integer() && s.get<std::int64_t>() >= 0)) {
      fail("wind.seed", "expected a non-negative integer");
    }
    w.wind.seed = s.get<std::uint64_t>();
  }
}

void read_obstacle(const json& j, const std::string& path, std::size_t i, World& w) {
  if (!j.is_object()) fail(path, std::string("expected an object, got ") + type_name(j));
  if (!j.contains("type")) fail(path + ".type", "missing (required: \"box\" or \"cylinder\")");
  const json& t = j.at("type");
  const std::string type = t.is_string() ? t.get<std::string>() : "";
  if (type == "box") {
    const Obj o(j, path, {"type", "name", "north_m", "east_m", "alt_m"});
    const auto n = o.range("north_m");
    const auto e = o.range("east_m");
    const auto a = o.range("alt_m");
    if (a.first < 0.0) o.fail_at("alt_m", "low must be >= 0 (the ground)");
    w.boxes.push_back({o.text("name", "box" + std::to_string(i)),
                       {n.first, e.first, -a.second},
                       {n.second, e.second, -a.first}});
  } else if (type == "cylinder") {
    const Obj o(j, path, {"type", "name", "north_m", "east_m", "radius_m", "alt_m"});
    const auto a = o.range("alt_m");
    if (a.first < 0.0) o.fail_at("alt_m", "low must be >= 0 (the ground)");
    w.cylinders.push_back({o.text("name", "cylinder" + std::to_string(i)), o.number("north_m"),
                           o.number("east_m"), o.positive("radius_m"), a.first, a.second});
  } else {
    fail(path + ".type", "expected \"box\" or \"cylinder\"");
  }
}

void read_gate(const json& j, const std::string& path, std::size_t i, World& w) {
  const Obj o(j, path, {"name", "north_m", "east_m", "alt_m", "heading_deg", "width_m", "height_m"});
  Gate g;
  g.name = o.text("name", "gate" + std::to_string(i));
  g.center_ned_m = {o.number("north_m"), o.number("east_m"), -o.positive("alt_m")};
  g.heading_deg = o.number("heading_deg", 0.0);
  g.width_m = o.positive("width_m", 2.0);
  g.height_m = o.positive("height_m", 2.0);
  w.gates.push_back(g);
}

void read_object(const json& j, const std::string& path, std::size_t i, World& w) {
  const Obj o(j, path, {"name", "north_m", "east_m", "alt_m", "mass_kg", "grasp_radius_m", "height_m"});
  GraspableObject g;
  g.name = o.text("name", "object" + std::to_string(i));
  const double n = o.number("north_m"), e = o.number("east_m");
  g.mass_kg = o.positive("mass_kg", 0.3);
  g.grasp_radius_m = o.positive("grasp_radius_m", 0.3);
  g.height_m = o.positive("height_m", 0.2);
  // Without alt_m the object rests on whatever is under it (a shelf top or the ground).
  const double alt = o.has("alt_m") ? o.number("alt_m") : support_altitude(w, n, e, 1e9) + g.height_m;
  if (alt < 0.0) o.fail_at("alt_m", "must be >= 0");
  g.pos_ned_m = {n, e, -alt};
  w.objects.push_back(g);
}

/// Reads root[key] as an array, calling read(element, "key[i]", i, world) on each.
template <class F>
void read_array(const Obj& root, const char* key, World& w, F read) {
  if (!root.has(key)) return;
  const json& a = root.at(key);
  if (!a.is_array()) fail(key, std::string("expected an array, got ") + type_name(a));
  for (std::size_t i = 0; i < a.size(); ++i) {
    read(a[i], std::string(key) + "[" + std::to_string(i) + "]", i, w);
  }
}

void check_unique_names(const World& w) {
  std::set<std::string> seen;
  auto check = [&seen](const std::string& name, const std::string& where) {
    if (!seen.insert(name).second) fail(where, "duplicate name \"" + name + "\"");
  };
  for (const auto& b : w.boxes) check(b.name, "obstacles (box " + b.name + ")");
  for (const auto& c : w.cylinders) check(c.name, "obstacles (cylinder " + c.name + ")");
  for (const auto& g : w.gates) check(g.name, "gates (" + g.name + ")");
  for (const auto& o : w.objects) check(o.name, "objects (" + o.name + ")");
}

/// The drone starts on the ground: its start point must not lie inside an obstacle's footprint.
void check_start_is_free(const World& w) {
  const Vec3 p = w.start.pos_ned_m;
  for (const BoxObstacle& b : w.boxes) {
    if (b.max_ned_m.z >= 0.0 && p.x >= b.min_ned_m.x && p.x <= b.max_ned_m.x && p.y >= b.min_ned_m.y &&
        p.y <= b.max_ned_m.y) {
      fail("start", "lies inside obstacle \"" + b.name + "\"");
    }
  }
  for (const CylinderObstacle& c : w.cylinders) {
    const double dn = p.x - c.north_m, de = p.y - c.east_m;
    if (c.bottom_alt_m <= 0.0 && dn * dn + de * de <= c.radius_m * c.radius_m) {
      fail("start", "lies inside obstacle \"" + c.name + "\"");
    }
  }
}

World read_world(const json& j) {
  const Obj root(j, "", {"version", "name", "bounds", "start", "wind", "obstacles", "gates", "objects"});
  if (root.has("version") &&
      !(root.at("version").is_number_integer() && root.at("version").get<int>() == 1)) {
    fail("version", "unsupported (expected 1)");
  }
  World w;
  w.name = root.text("name", "unnamed");
  read_bounds(root, w);
  read_start(root, w);
  read_wind(root, w);
  read_array(root, "obstacles", w, read_obstacle);
  read_array(root, "gates", w, read_gate);
  read_array(root, "objects", w, read_object);
  check_unique_names(w);
  check_start_is_free(w);
  return w;
}

}  // namespace

WorldLoad parse_world(std::string_view json_text, std::string_view source) {
  const std::string src(source);
  json j;
  try {
    j = json::parse(json_text.begin(), json_text.end());
  } catch (const json::parse_error& e) {
    // e.byte is 1-based: the byte at which parsing failed.
    const auto [line, col] = line_col(json_text, e.byte > 0 ? e.byte - 1 : 0);
    return {std::nullopt,
            src + ":" + std::to_string(line) + ":" + std::to_string(col) + ": invalid JSON: " + e.what()};
  } catch (const json::exception& e) {
    // A number beyond a double (1e999) is out_of_range 406, not a parse_error: refused the same way.
    return {std::nullopt, src + ": invalid JSON: " + e.what()};
  }
  try {
    return {read_world(j), ""};
  } catch (const FieldError& e) {
    return {std::nullopt, src + ": " + e.what()};
  } catch (const json::exception& e) {
    return {std::nullopt, src + ": " + e.what()};
  }
}

WorldLoad load_world_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return {std::nullopt, path + ": cannot open"};
  std::ostringstream ss;
  ss << in.rdbuf();
  return parse_world(ss.str(), path);
}

}  // namespace g2u::sim
