// Session recording: sustained 1 kHz recording with zero loss and the writer's CPU, bytes per hour
// of flight at 200 Hz, and a series query over a one-hour session downsampled to 2000 points.
#include <benchmark/benchmark.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>

#include <chrono>
#include <thread>

#include "storage/recorder.hpp"
#include "storage/session_store.hpp"
#include "storage/storage_test_util.hpp"
#include "storage/telemetry_pack.hpp"

namespace {

using namespace g2u;
using namespace g2u::storage;

double process_cpu_s() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<double>(u.ru_utime.tv_sec + u.ru_stime.tv_sec) +
         1e-6 * static_cast<double>(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}
std::int64_t file_size(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 ? st.st_size : 0;
}

// Feeds a session of `seconds` at `rate_hz` glove frames: per frame a datagram (wrist with mag +
// 4 fingers), an estimate and a command; with `full` also the 50 Hz tick + command, 50 Hz
// telemetry (input and stream) and a 10 Hz haptic refresh. Never outruns the queue: waits while
// it is more than half full (what a real-time 1 kHz glove could never do), so loss means the
// writer fell behind.
struct Fed {
  std::uint64_t records = 0;
  std::uint64_t datagram_bytes = 0;
};
Fed feed(Recorder& r, int seconds, int rate_hz, bool full, std::size_t capacity) {
  Fed f;
  test::DatagramMaker maker(2);
  const TimeUs start = 1'000'000;
  r.begin_session(SessionInfo{"G2U-01", "sim", "{}", "bench", 0, start, ""});
  const int frames = seconds * rate_hz;
  const TimeUs step = 1'000'000 / rate_hz;
  for (int i = 0; i < frames; ++i) {
    const TimeUs now = start + step * i;
    const double t_s = static_cast<double>(i) / rate_hz;
    const std::string d = maker.next(static_cast<std::uint32_t>(i), static_cast<std::uint64_t>(now));
    f.datagram_bytes += d.size();
    r.input(InputKind::glove_datagram, now, d);
    // The console records estimates at <= 100 Hz (server/app/engine.cpp); the 1 kHz stress run
    // records one per frame.
    const bool estimate = !full || rate_hz <= 100 || i % (rate_hz / 100) == 0;
    if (estimate) r.estimate(now, test::make_pose(t_s, static_cast<std::uint64_t>(now)));
    r.command(now, test::make_command(now, t_s));
    f.records += estimate ? 3 : 2;
    const int per_50hz = rate_hz / 50;
    if (full && i % per_50hz == 0) {
      const Telemetry t = test::make_telemetry(now + 7, t_s);
      r.input(InputKind::tick, now + 3, {});
      r.command(now + 3, test::make_command(now + 3, t_s));
      r.input(InputKind::telemetry, t.now_us, pack_telemetry(t));
      r.telemetry(t);
      f.records += 4;
      if (i % (rate_hz / 10) == 0) {
        r.haptic(now, HapticCue{1, 0.4, HapticPattern::pulse, 250, 600});
        ++f.records;
      }
    }
    if ((i & 255) == 0) {
      while (r.stats().queue_depth > capacity / 2)
        std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
  }
  r.end_session(start + step * frames, "stop");
  return f;
}

void BM_Record1kHzFor60s(benchmark::State& state) {
  for (auto _ : state) {
    test::TempDir dir;
    RecorderOptions o;
    const double cpu0 = process_cpu_s(), me0 = thread_cpu_s();
    const auto t0 = std::chrono::steady_clock::now();
    Fed f;
    RecorderStats st;
    {
      Recorder r(dir.file("g2u.db"), o);
      f = feed(r, 60, 1000, false, o.queue_capacity);
      r.flush();
      st = r.stats();
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double feeder_cpu = thread_cpu_s() - me0;
    const double process_cpu = process_cpu_s() - cpu0;
    const double writer_cpu = st.writer_cpu_s;
    state.SetIterationTime(wall);
    state.counters["dropped"] = static_cast<double>(st.dropped);
    state.counters["records"] = static_cast<double>(f.records);
    state.counters["records_per_s"] = static_cast<double>(f.records) / wall;
    state.counters["x_realtime"] = 60.0 / wall;
    state.counters["writer_cpu_s_per_60s"] = writer_cpu;
    state.counters["feeder_cpu_s"] = feeder_cpu;
    state.counters["process_cpu_s"] = process_cpu;
    state.counters["writer_cpu_pct_at_1kHz"] = 100.0 * writer_cpu / 60.0;
    state.counters["MB_per_h_at_1kHz"] = static_cast<double>(file_size(dir.file("g2u.db"))) * 60.0 / 1e6;
    if (st.dropped != 0 || st.written != f.records + 0) state.SkipWithError("records were lost");
  }
}
BENCHMARK(BM_Record1kHzFor60s)->Unit(benchmark::kMillisecond)->UseManualTime()->Iterations(1);

// A one-hour flight at 200 Hz with every stream, built once; its file size is the bytes per hour.
struct HourSession {
  test::TempDir dir;
  std::string path;
  std::int64_t id = 0;
  std::int64_t bytes = 0;
  std::uint64_t datagram_bytes = 0;
  std::uint64_t dropped = 0;
  std::int64_t stream_bytes[5] = {};
  std::int64_t stream_chunks[5] = {};
  HourSession() : path(dir.file("hour.db")) {
    {
      Recorder r(path);
      const Fed f = feed(r, 3600, 200, true, RecorderOptions{}.queue_capacity);
      datagram_bytes = f.datagram_bytes;
      r.flush();
      dropped = r.stats().dropped;
    }
    bytes = file_size(path);  // the last connection checkpointed and removed the WAL
    sqlite3* db = nullptr;
    sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr);
    sqlite3_stmt* st = nullptr;
    sqlite3_prepare_v2(db, "SELECT stream, sum(length(data)), count(*) FROM chunks GROUP BY stream", -1, &st,
                       nullptr);
    while (sqlite3_step(st) == SQLITE_ROW) {
      stream_bytes[sqlite3_column_int(st, 0)] = sqlite3_column_int64(st, 1);
      stream_chunks[sqlite3_column_int(st, 0)] = sqlite3_column_int64(st, 2);
    }
    sqlite3_finalize(st);
    sqlite3_close(db);
    id = SessionStore(path).list()[0]["id"].get<std::int64_t>();
  }
};
HourSession& hour() {
  static HourSession h;
  return h;
}

void BM_SeriesQueryOneHourTo2000Points(benchmark::State& state) {
  HourSession& h = hour();
  SessionStore store(h.path);
  const std::vector<std::string> names = {"hand.tilt_forward_deg"};
  std::size_t points = 0;
  for (auto _ : state) {
    const auto j = store.series(h.id, names, std::nullopt, std::nullopt, 2000);
    points = (*j)["t_s"].size();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["MB_per_h_at_200Hz"] = static_cast<double>(h.bytes) / 1e6;
  state.counters["raw_datagram_MB_per_h"] = static_cast<double>(h.datagram_bytes) / 1e6;
  state.counters["dropped"] = static_cast<double>(h.dropped);
  const char* names_of[5] = {"inputs", "estimates", "commands", "telemetry", "haptics"};
  for (int s = 0; s < 5; ++s) {
    state.counters[std::string("MB_") + names_of[s]] = static_cast<double>(h.stream_bytes[s]) / 1e6;
    state.counters[std::string("chunks_") + names_of[s]] = static_cast<double>(h.stream_chunks[s]);
  }
}
BENCHMARK(BM_SeriesQueryOneHourTo2000Points)->Unit(benchmark::kMillisecond);

// Three series from two streams (estimates and telemetry) over the same hour.
void BM_SeriesQueryOneHour3SeriesTo2000Points(benchmark::State& state) {
  HourSession& h = hour();
  SessionStore store(h.path);
  const std::vector<std::string> names = {"hand.tilt_forward_deg", "cmd.forward_m_s", "uav.ground_speed_m_s"};
  for (auto _ : state) {
    const auto j = store.series(h.id, names, std::nullopt, std::nullopt, 2000);
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_SeriesQueryOneHour3SeriesTo2000Points)->Unit(benchmark::kMillisecond);

// A ten-second window of the hour at full resolution (the review's zoomed-in view).
void BM_SeriesQueryTenSecondWindow(benchmark::State& state) {
  HourSession& h = hour();
  SessionStore store(h.path);
  const std::vector<std::string> names = {"hand.tilt_forward_deg"};
  for (auto _ : state) {
    const auto j = store.series(h.id, names, 1800.0, 1810.0, 2000);
    benchmark::DoNotOptimize(j);
  }
}
BENCHMARK(BM_SeriesQueryTenSecondWindow)->Unit(benchmark::kMillisecond);

}  // namespace
