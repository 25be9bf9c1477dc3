// Writes the seed corpus of every fuzz target (tests/fuzz/*_fuzz.cpp) from the project's own code:
// the virtual glove's datagrams, the console's haptic encoder, the MAVLink encoder, the default
// config, the shipped data/ files and the recorder's encoders. Nothing is downloaded or copied.
//
// Usage: g2u_fuzz_seeds OUT_DIR   (writes OUT_DIR/<target>/<name>, one input per file)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/config.hpp"
#include "app/haptic_json.hpp"
#include "glove/glove_model.hpp"
#include "glove/scenario.hpp"
#include "storage/column_codec.hpp"
#include "storage/input_codec.hpp"
#include "storage/streams.hpp"
#include "storage/telemetry_pack.hpp"
#include "uav/mavlink/codec.hpp"

namespace {

namespace fs = std::filesystem;
namespace st = g2u::storage;
namespace mav = g2u::mavlink;

fs::path g_out;
std::size_t g_written = 0;

void write_seed(const std::string& target, const std::string& name, const std::string& bytes) {
  const fs::path dir = g_out / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary) << bytes;
  ++g_written;
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Datagrams of a shipped scenario from the virtual glove's model (as `g2u glove-sim` sends them).
std::vector<std::string> glove_datagrams(const std::string& scenario, std::size_t count,
                                         std::uint8_t layout) {
  const g2u::glove::ScenarioSpec spec = g2u::glove::load_scenario_file(
      g2u::glove::resolve_scenario(scenario, g2u::glove::default_scenario_dir()));
  g2u::glove::GloveModelParams p;
  p.layout_mask = layout;
  g2u::glove::GloveModel model(p, g2u::glove::imu_params_for(spec, layout),
                               std::make_shared<g2u::glove::Scenario>(spec, 1));
  std::vector<std::string> out;
  for (std::uint64_t k = 0; out.size() < count && k < count * 4; k += 7) {
    const g2u::glove::ModelFrame f = model.frame(k);
    if (!f.bytes.empty()) out.emplace_back(f.bytes);
  }
  return out;
}

std::string join(const std::vector<std::string>& parts, char sep) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (i > 0) out.push_back(sep);
    out += parts[i];
  }
  return out;
}

void glove_frame_seeds() {
  const std::vector<std::string> flight = glove_datagrams("flight", 6, 0x0F);
  const std::vector<std::string> all_fingers = glove_datagrams("grip", 3, 0x3F);
  for (std::size_t i = 0; i < flight.size(); ++i)
    write_seed("glove_frame", "flight-" + std::to_string(i), flight[i]);
  write_seed("glove_frame", "grip-all-fingers", all_fingers[0]);
  write_seed("glove_frame", "stream", join(flight, '\0'));
  // Out of order: a duplicate, a late frame, then the stream moving on.
  write_seed("glove_frame", "reordered", join({flight[0], flight[2], flight[1], flight[2], flight[3]}, '\0'));
}

// Signed datagrams (docs/protocol.md, "Authenticated frames") with the key the glove_auth target
// uses (bytes 0..31), as the firmware core signs them; a stream, a replay and an unsigned frame.
void glove_auth_seeds() {
  const g2u::glove::ScenarioSpec spec = g2u::glove::load_scenario_file(
      g2u::glove::resolve_scenario("flight", g2u::glove::default_scenario_dir()));
  g2u::glove::GloveModelParams p;
  p.sign = true;
  for (std::size_t i = 0; i < g2u::fw::kGloveKeyBytes; ++i) p.key.bytes[i] = static_cast<std::uint8_t>(i);
  p.boot = 5;
  g2u::glove::GloveModel model(p, g2u::glove::imu_params_for(spec, p.layout_mask),
                               std::make_shared<g2u::glove::Scenario>(spec, 1));
  std::vector<std::string> signed_frames;
  for (std::uint64_t k = 0; k < 4; ++k) signed_frames.emplace_back(model.frame(k).bytes);
  write_seed("glove_auth", "signed", signed_frames[0]);
  write_seed("glove_auth", "stream", join(signed_frames, '\0'));
  write_seed("glove_auth", "replay", join({signed_frames[0], signed_frames[1], signed_frames[0]}, '\0'));
  const std::vector<std::string> plain = glove_datagrams("flight", 1, 0x0F);
  write_seed("glove_auth", "unsigned", plain[0]);
}

void haptic_seeds() {
  struct Cue {
    int level;
    double intensity;
    g2u::HapticPattern pattern;
    std::uint32_t period_ms, ttl_ms;
  };
  const Cue cues[] = {{0, 0.0, g2u::HapticPattern::off, 0, 600},
                      {2, 0.7, g2u::HapticPattern::pulse, 250, 600},
                      {5, 1.0, g2u::HapticPattern::continuous, 0, 10000},
                      {9, 0.35, g2u::HapticPattern::pulse, 20, 1}};
  std::vector<std::string> records;
  std::uint32_t seq = 17;
  for (const Cue& c : cues) {
    const std::string d =
        g2u::app::haptic_datagram({c.level, c.intensity, c.pattern, c.period_ms, c.ttl_ms}, seq++);
    // A record: 2-byte time step (ms) then the datagram.
    const std::string record = std::string("\x32\x00", 2) + d;
    write_seed("haptic_command", "cue-" + std::to_string(c.level), record);
    records.push_back(record);
  }
  write_seed("haptic_command", "sequence", join(records, '\0'));
}

// Every message of ours, with its fields taken from a byte pattern (decode of a filled payload).
template <class M>
void add_message(mav::Encoder& enc, std::string& stream, std::uint8_t fill) {
  std::array<std::uint8_t, M::kMaxLen> payload{};
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(fill + 31 * i);
  const std::vector<std::uint8_t> frame = enc.encode(M::decode(payload));
  stream.append(frame.begin(), frame.end());
}

template <std::size_t... I>
void add_all_messages(mav::Encoder& enc, std::string& stream, std::uint8_t fill, std::index_sequence<I...>) {
  (add_message<std::variant_alternative_t<I, mav::Message>>(enc, stream, fill), ...);
}

void mavlink_seeds() {
  constexpr auto kAll = std::make_index_sequence<std::variant_size_v<mav::Message>>();
  mav::Encoder autopilot(1, 1);
  std::string all;
  add_all_messages(autopilot, all, 3, kAll);
  write_seed("mavlink", "all-messages", std::string(1, '\x07') + all);  // first byte: chunk size
  mav::Encoder gcs(255, 190);
  std::string zeros;
  add_all_messages(gcs, zeros, 0, kAll);
  write_seed("mavlink", "zero-payloads", std::string(1, '\x00') + zeros);
  // Garbage around a frame, and a frame cut short.
  write_seed("mavlink", "garbage-around", std::string("\x20\xfd\x01\xfe", 4) + all.substr(0, 40) + "\xfd");
}

void http_seeds() {
  const std::string config = g2u::app::to_json(g2u::app::default_config()).dump();
  const std::vector<std::pair<std::string, std::string>> requests = {
      {"get-info", "GET /api/info\n"},
      {"get-state", "GET /api/state\n"},
      {"get-openapi", "GET /api/openapi.json\n"},
      {"pose-reset", "POST /api/pose/reset\n"},
      {"takeoff", "POST /api/uav/takeoff\n{\"alt_m\":2.5}"},
      {"takeoff-bad", "POST /api/uav/takeoff\n{\"alt_m\":\"high\"}"},
      {"arm", "POST /api/uav/arm\n"},
      {"land", "POST /api/uav/land\n"},
      {"gripper", "POST /api/uav/gripper/close\n"},
      {"get-config", "GET /api/config\n"},
      {"put-config", "PUT /api/config\n" + config},
      {"put-config-part",
       "PUT /api/config\n{\"haptics\":{\"speed_thresholds_m_s\":[1,2,3]},\"limits\":{\"max_alt_m\":20}}"},
      {"calibration", "GET /api/calibration\n"},
      {"calibration-start", "POST /api/calibration/gyro_bias/start\n"},
      {"calibration-save", "POST /api/calibration/save\n"},
      {"sessions", "GET /api/sessions\n"},
      {"session-start", "POST /api/sessions/start\n"},
      {"session-stop", "POST /api/sessions/1/stop\n"},
      {"session", "GET /api/sessions/1\n"},
      {"session-notes", "PUT /api/sessions/1\n{\"notes\":\"gusty, second battery\"}"},
      {"series",
       "GET "
       "/api/sessions/1/series?names=hand.tilt_forward_deg,cmd.forward_m_s&from=0&to=5000&max_points=200\n"},
      {"export", "GET /api/sessions/1/export.csv?stream=command\n"},
      {"delete", "DELETE /api/sessions/2\n"},
      {"token-query", "GET /api/state?token=abc%20def&x=1+2\n"},
  };
  for (const auto& [name, text] : requests) write_seed("http_routes", name, text);
}

void file_seeds(const std::string& target, const fs::path& dir) {
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    if (e.path().extension() == ".json")
      write_seed(target, e.path().filename().string(), read_file(e.path()));
  }
}

void config_seeds() {
  write_seed("config", "defaults.json", g2u::app::to_json(g2u::app::default_config()).dump(2));
  write_seed("config", "data-config.json", read_file(fs::path(G2U_SOURCE_DIR) / "data" / "config.json"));
  write_seed("config", "partial.json", R"({"glove": {"id": "G2U-01"}, "limits": {"max_speed_m_s": 3.0}})");
}

g2u::Telemetry sample_telemetry(int i) {
  g2u::Telemetry t;
  t.now_us = 1'000'000 + i * 20'000;
  t.link_ok = true;
  t.armed = i % 2 == 0;
  t.landed = g2u::LandedState::in_air;
  t.mode = "OFFBOARD";
  t.pos_ned_m = {0.1 * i, -0.05 * i, -2.0};
  t.vel_ned_m_s = {0.5, 0.1 * i, 0.0};
  t.yaw_rad = 0.01 * i;
  t.battery_v = 15.8 - 0.001 * i;
  t.battery_pct = 80.0;
  return t;
}

void column_seeds() {
  const st::Stream streams[] = {st::Stream::estimate, st::Stream::command, st::Stream::telemetry,
                                st::Stream::haptic};
  for (int s = 0; s < 4; ++s) {
    st::ColumnEncoder e(st::columns_of(streams[s]));
    for (int i = 0; i < 6; ++i) {
      const g2u::TimeUs now = 1'000'000 + i * 10'000;
      switch (streams[s]) {
        case st::Stream::estimate: {
          g2u::HandPose p;
          p.t_us = static_cast<std::uint64_t>(now);
          st::encode_estimate(e, now, p);
          break;
        }
        case st::Stream::command: {
          g2u::FlightCommand c;
          c.now_us = now;
          c.forward_m_s = 0.25 * i;
          c.yaw_rate_deg_s = -3.0 * i;
          c.motion_enabled = true;
          st::encode_command(e, now, c);
          break;
        }
        case st::Stream::telemetry:
          st::encode_telemetry(e, sample_telemetry(i));
          break;
        default:
          st::encode_haptic(e, now, {i % 3, 0.5, g2u::HapticPattern::pulse, 250, 600});
          break;
      }
    }
    write_seed("column_codec", std::string(st::to_string(streams[s])) + "-block",
               std::string(1, static_cast<char>(s)) + e.finish());
  }
}

void input_seeds() {
  const std::vector<std::string> frames = glove_datagrams("flight", 8, 0x0F);
  // Round-trip mode (first byte even): [kind | flags][2-byte time step][1-byte length][payload].
  std::string items(1, '\0');
  auto item = [&items](st::InputKind kind, bool end_chunk, std::uint16_t step_us,
                       const std::string& payload) {
    const std::string p = payload.substr(0, 255);
    items.push_back(static_cast<char>(static_cast<unsigned>(kind) | (end_chunk ? 4u : 0u)));
    items.push_back(static_cast<char>(step_us & 0xff));
    items.push_back(static_cast<char>(step_us >> 8));
    items.push_back(static_cast<char>(p.size()));
    items += p;
  };
  for (std::size_t i = 0; i < frames.size(); ++i) {
    item(st::InputKind::glove_datagram, i == 3, 5000, frames[i]);
    if (i % 2 == 0)
      item(st::InputKind::telemetry, false, 100, st::pack_telemetry(sample_telemetry(static_cast<int>(i))));
    if (i % 4 == 0) item(st::InputKind::tick, false, 20, "");
  }
  write_seed("input_codec", "round-trip", items);
  // Damaged-chunk mode (first byte odd): the inflated bytes of a chunk as the recorder writes it.
  st::InputEncoder enc;
  g2u::TimeUs now = 1'000'000;
  for (const std::string& f : frames) enc.add(st::InputKind::glove_datagram, now += 5000, f);
  enc.add(st::InputKind::telemetry, now += 100, st::pack_telemetry(sample_telemetry(1)));
  enc.add(st::InputKind::tick, now += 100, "");
  std::size_t raw_size = 0;
  const std::string chunk = enc.finish_chunk(raw_size);
  write_seed("input_codec", "chunk", std::string(1, '\x01') + st::inflate_bytes(chunk, raw_size));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: g2u_fuzz_seeds OUT_DIR\n");
    return 2;
  }
  g_out = argv[1];
  const fs::path data = fs::path(G2U_SOURCE_DIR) / "data";
  glove_frame_seeds();
  glove_auth_seeds();
  haptic_seeds();
  mavlink_seeds();
  http_seeds();
  config_seeds();
  file_seeds("scenario", data / "scenarios");
  file_seeds("world", data / "worlds");
  column_seeds();
  input_seeds();
  std::printf("g2u_fuzz_seeds: %zu seeds in %s\n", g_written, g_out.c_str());
  return 0;
}
