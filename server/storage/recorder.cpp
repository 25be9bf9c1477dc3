// Session recorder: bounded queue, writer thread, batched transactions.
#include "storage/recorder.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <time.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <mutex>
#include <thread>
#include <utility>
#include <variant>
#include <vector>

#include "storage/retention.hpp"
#include "storage/schema.hpp"
#include "storage/session_writer.hpp"

namespace g2u::storage {
namespace {

struct BeginRec {
  std::int64_t id;
  SessionInfo info;
};
struct EndRec {
  TimeUs now_us;
  std::string reason;
};
struct InputRec {
  InputKind kind;
  TimeUs now_us;
  std::string payload;
};
struct EstimateRec {
  TimeUs now_us;
  HandPose pose;
};
struct CommandRec {
  TimeUs now_us;
  FlightCommand cmd;
};
struct HapticRec {
  TimeUs now_us;
  HapticCue cue;
};
struct EventRec {
  TimeUs now_us;
  std::string kind;
  std::string json;
};
using Record =
    std::variant<BeginRec, EndRec, InputRec, EstimateRec, CommandRec, Telemetry, HapticRec, EventRec>;

std::int64_t unix_ms_now() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

// The console lock: one recording console per database file.
int take_lock(const std::string& db_path) {
  const std::string lock_path = db_path + ".lock";
  const int fd = ::open(lock_path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) {
    throw StartupError("cannot create the lock file " + lock_path + " beside the session database: " +
                       std::strerror(errno) + "; check the directory's permissions, or pass --db PATH");
  }
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    ::close(fd);
    throw StartupError(
        "the session database " + db_path +
        " is in use (locked by another process): is another g2u serve running? Stop it, or pass --db PATH");
  }
  return fd;
}

// Closes the sessions a crash left open: ended at their last recorded time, marked interrupted.
void close_interrupted(sql::Db& db) {
  db.exec(
      "UPDATE sessions SET interrupted = 1, end_reason = 'interrupted', end_us = last_us, "
      "ended_unix_ms = started_unix_ms + (last_us - start_us) / 1000 WHERE end_us IS NULL");
}

}  // namespace

struct Recorder::Impl {
  std::string path;
  RecorderOptions opt;
  int lock_fd = -1;
  std::unique_ptr<sql::Db> db;  // used by the writer thread only once it runs

  mutable std::mutex m;
  std::condition_variable wake;     // the writer waits on it
  std::condition_variable flushed;  // flush() waits on it
  std::vector<Record> queue;
  std::size_t data_in_queue = 0;  // records counted against the capacity
  bool stopping = false;
  std::uint64_t flush_requested = 0, flush_done = 0;
  std::optional<std::int64_t> current;
  std::int64_t next_id = 1;
  RecorderStats st;
  std::thread writer;

  // Writer-thread state.
  std::unique_ptr<SessionWriter> session;

  bool push_data(Record&& r) {
    std::lock_guard lk(m);
    if (!current) {
      ++st.no_session;
      return false;
    }
    if (data_in_queue >= opt.queue_capacity) {
      ++st.dropped;
      ++pending_session_drops;
      return false;
    }
    queue.push_back(std::move(r));
    ++data_in_queue;
    ++st.enqueued;
    st.queue_high_water = std::max(st.queue_high_water, data_in_queue);
    if (data_in_queue >= static_cast<std::size_t>(opt.batch_max_rows)) wake.notify_one();
    return true;
  }
  void push_control(Record&& r) {  // never refused: begin and end must not be lost
    std::lock_guard lk(m);
    queue.push_back(std::move(r));
    wake.notify_one();
  }
  std::int64_t pending_session_drops = 0;  // queue-full drops not yet charged to the session
  bool retention_due = false;
  std::int64_t batch_drops = 0;  // writer thread: drops not yet charged to a session row

  void run();
  void process(std::vector<Record>& batch);
  void apply(Record& r);
  void finish_session(TimeUs now_us, const std::string& reason);
  void retention();
};

void Recorder::Impl::apply(Record& r) {
  std::visit(
      [this](auto& v) {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, BeginRec>) {
          if (session) finish_session(v.info.start_us, "new_session");
          session = std::make_unique<SessionWriter>(*db, v.id, v.info);
          session->insert_row();
          sql::Statement s(*db,
                           "INSERT INTO meta(key, value) VALUES('next_session_id', ?1) "
                           "ON CONFLICT(key) DO UPDATE SET value = excluded.value");
          s.bind_text(1, std::to_string(v.id + 1)).run();
        } else if constexpr (std::is_same_v<T, EndRec>) {
          if (!session) return;
          session->add_dropped(std::exchange(batch_drops, 0));
          finish_session(v.now_us, v.reason);
        } else if (!session) {
          return;  // data queued for a session that is already closed: impossible by construction
        } else if constexpr (std::is_same_v<T, InputRec>) {
          session->input(v.kind, v.now_us, v.payload);
        } else if constexpr (std::is_same_v<T, EstimateRec>) {
          session->estimate(v.now_us, v.pose);
        } else if constexpr (std::is_same_v<T, CommandRec>) {
          session->command(v.now_us, v.cmd);
        } else if constexpr (std::is_same_v<T, Telemetry>) {
          session->telemetry(v);
        } else if constexpr (std::is_same_v<T, HapticRec>) {
          session->haptic(v.now_us, v.cue);
        } else if constexpr (std::is_same_v<T, EventRec>) {
          session->event(v.now_us, v.kind, v.json);
        }
      },
      r);
}

void Recorder::Impl::finish_session(TimeUs now_us, const std::string& reason) {
  session->write_end(now_us, reason);
  session.reset();
  retention_due = true;
}

void Recorder::Impl::process(std::vector<Record>& batch) {
  std::size_t data = 0;
  for (const Record& r : batch)
    data += (std::holds_alternative<BeginRec>(r) || std::holds_alternative<EndRec>(r)) ? 0 : 1;
  std::int64_t drops = 0;
  {
    std::lock_guard lk(m);
    drops = pending_session_drops;
    pending_session_drops = 0;
  }
  try {
    sql::Transaction tx(*db);
    batch_drops = drops;  // charged to the session the drops happened in (ended in this batch or open)
    for (Record& r : batch) apply(r);
    if (session) {
      session->add_dropped(std::exchange(batch_drops, 0));
      session->write_pending();
    }
    tx.commit();
    std::lock_guard lk(m);
    st.written += data;
    ++st.batches;
    st.healthy = true;
  } catch (const std::exception& e) {
    if (session) session->discard_pending();
    std::lock_guard lk(m);
    st.dropped += data;
    ++st.write_errors;
    st.healthy = false;
    st.last_error = e.what();
  }
  if (retention_due) retention();
}

void Recorder::Impl::retention() {
  retention_due = false;
  if (opt.retention_max_bytes <= 0 && opt.retention_max_age_days <= 0) return;
  try {
    const std::optional<std::int64_t> running = session ? std::optional(session->id()) : std::nullopt;
    const int n = apply_retention(*db, opt, running, unix_ms_now());
    std::lock_guard lk(m);
    st.sessions_removed += static_cast<std::uint64_t>(n);
  } catch (const std::exception& e) {
    std::lock_guard lk(m);
    st.last_error = std::string("retention: ") + e.what();
  }
}

void Recorder::Impl::run() {
  const auto interval = std::chrono::milliseconds(std::max(1, opt.flush_interval_ms));
  std::vector<Record> batch;
  for (;;) {
    std::uint64_t ticket = 0;
    bool stop = false;
    {
      std::unique_lock lk(m);
      wake.wait_for(lk, interval, [&] {
        return stopping || flush_requested != flush_done ||
               data_in_queue >= static_cast<std::size_t>(opt.batch_max_rows);
      });
      batch.swap(queue);
      data_in_queue = 0;
      ticket = flush_requested;
      stop = stopping;
    }
    if (!batch.empty()) process(batch);
    batch.clear();
    timespec cpu{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &cpu);
    {
      std::lock_guard lk(m);
      flush_done = ticket;
      st.queue_depth = data_in_queue;
      st.writer_cpu_s = static_cast<double>(cpu.tv_sec) + 1e-9 * static_cast<double>(cpu.tv_nsec);
    }
    flushed.notify_all();
    if (stop) {
      std::lock_guard lk(m);
      if (queue.empty()) return;
    }
  }
}

Recorder::Recorder(const std::string& db_path, RecorderOptions options) : impl_(std::make_unique<Impl>()) {
  Impl& d = *impl_;
  d.path = db_path;
  d.opt = options;
  d.db = open_database(db_path);  // creates the directory, so the lock file can live beside it
  d.lock_fd = take_lock(db_path);
  try {
    close_interrupted(*d.db);
    const std::int64_t max_id = d.db->scalar_int("SELECT coalesce(max(id), 0) FROM sessions");
    const std::int64_t meta_next = d.db->scalar_int(
        "SELECT coalesce(CAST(value AS INTEGER), 1) FROM meta WHERE key = 'next_session_id'", 1);
    d.next_id = std::max(max_id + 1, meta_next);
  } catch (const sql::Error& e) {
    ::close(d.lock_fd);
    throw_startup_error(db_path, e);
  }
  d.retention();
  d.writer = std::thread([&d] { d.run(); });
}

Recorder::~Recorder() {
  Impl& d = *impl_;
  if (session_id()) end_session(0, "shutdown");
  {
    std::lock_guard lk(d.m);
    d.stopping = true;
  }
  d.wake.notify_one();
  d.writer.join();
  d.db.reset();
  if (d.lock_fd >= 0) ::close(d.lock_fd);
}

std::int64_t Recorder::begin_session(const SessionInfo& info) {
  Impl& d = *impl_;
  std::int64_t id = 0;
  {
    std::lock_guard lk(d.m);
    id = d.next_id++;
    d.current = id;
  }
  d.push_control(BeginRec{id, info});
  return id;
}

void Recorder::end_session(TimeUs now_us, const std::string& reason) {
  Impl& d = *impl_;
  {
    std::lock_guard lk(d.m);
    if (!d.current) return;
    d.current.reset();
  }
  d.push_control(EndRec{now_us, reason});
}

std::optional<std::int64_t> Recorder::session_id() const {
  std::lock_guard lk(impl_->m);
  return impl_->current;
}

bool Recorder::input(InputKind kind, TimeUs now_us, std::string_view payload) {
  return impl_->push_data(InputRec{kind, now_us, std::string(payload)});
}
bool Recorder::estimate(TimeUs now_us, const HandPose& pose) {
  return impl_->push_data(EstimateRec{now_us, pose});
}
bool Recorder::command(TimeUs now_us, const FlightCommand& cmd) {
  return impl_->push_data(CommandRec{now_us, cmd});
}
bool Recorder::telemetry(const Telemetry& t) { return impl_->push_data(t); }
bool Recorder::haptic(TimeUs now_us, const HapticCue& cue) {
  return impl_->push_data(HapticRec{now_us, cue});
}
bool Recorder::event(TimeUs now_us, std::string_view kind, std::string_view json) {
  return impl_->push_data(EventRec{now_us, std::string(kind), std::string(json)});
}

RecorderStats Recorder::stats() const {
  std::lock_guard lk(impl_->m);
  RecorderStats s = impl_->st;
  s.queue_depth = impl_->data_in_queue;
  return s;
}

void Recorder::flush() {
  Impl& d = *impl_;
  std::unique_lock lk(d.m);
  const std::uint64_t ticket = ++d.flush_requested;
  d.wake.notify_one();
  d.flushed.wait(lk, [&] { return d.flush_done >= ticket; });
}

const std::string& Recorder::path() const { return impl_->path; }

}  // namespace g2u::storage
