// `g2u estimate`: runs the wrist estimator over an IMU CSV and writes quaternions to stdout.
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include "app/commands.hpp"
#include "app/estimate_series.hpp"
#include "app/imu_csv.hpp"
#include "g2u/wrist_estimator.hpp"

namespace g2u::app {

namespace {

constexpr const char* kHelp =
    "usage: g2u estimate --input FILE.csv --rate HZ [--filter madgwick|robust] [--no-mag] [--beta B]\n"
    "\n"
    "Runs the wrist orientation estimator over a CSV file and writes one orientation per input row.\n"
    "\n"
    "  --input FILE   CSV with the header line t_s,gx,gy,gz,ax,ay,az,mx,my,mz\n"
    "                 (s, deg/s, g, uT); mx,my,mz may be left empty on rows without a magnetometer.\n"
    "  --rate HZ      nominal sample rate (> 0). Each step integrates 1/HZ; where consecutive t_s\n"
    "                 differ from 1/HZ by more than half a period the measured difference is used\n"
    "                 instead (a gap), and a difference <= 0 or > 0.5 s integrates nothing.\n"
    "  --filter NAME  robust (default): bias estimation, acc low-passed in an almost-inertial frame,\n"
    "                 disturbance-gated magnetometer heading with 6-axis fallback;\n"
    "                 madgwick: Madgwick 2010 gradient descent (IMU / MARG), starts at identity.\n"
    "  --no-mag       ignore the magnetometer (6-axis: heading relative to the start).\n"
    "  --beta B       Madgwick gain in rad/s (>= 0, default 0.1); only with --filter madgwick.\n"
    "  --help         this text.\n"
    "\n"
    "Output (stdout): the header t_s,qw,qx,qy,qz and one row per input row: the orientation after\n"
    "that row, sensor-to-earth, earth frame ENU, scalar first. Rejected samples (NaN, bad time\n"
    "step) repeat the previous orientation; a summary of rejections goes to stderr.\n"
    "Exit status: 0 ok, 1 unreadable or malformed input (the line is named), 2 bad options.\n";

struct Options {
  std::string input;
  double rate_hz = 0.0;
  WristEstimatorParams params;
  bool beta_given = false;
};

bool parse_number(const std::string& text, double& out) {
  const char* b = text.data();
  const char* e = b + text.size();
  const auto r = std::from_chars(b, e, out);
  return r.ec == std::errc() && r.ptr == e && std::isfinite(out);
}

int usage_error(const std::string& msg) {
  std::fprintf(stderr, "g2u estimate: %s\n(see g2u estimate --help)\n", msg.c_str());
  return kExitUsage;
}

/// Parses the options; returns -1 to go on, or an exit code.
int parse_options(const Args& args, Options& o) {
  o.params.madgwick.beta = 0.1;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i], value;
    const bool has_eq = a.rfind("--", 0) == 0 && a.find('=') != std::string::npos;
    if (has_eq) {
      value = a.substr(a.find('=') + 1);
      a = a.substr(0, a.find('='));
    }
    auto take = [&](const char* name) -> bool {
      if (has_eq) return true;
      if (i + 1 >= args.size()) return false;
      value = args[++i];
      (void)name;
      return true;
    };
    if (a == "--help" || a == "-h") {
      std::fputs(kHelp, stdout);
      return kExitOk;
    } else if (a == "--input") {
      if (!take("--input") || value.empty()) return usage_error("--input needs a file name");
      o.input = value;
    } else if (a == "--rate") {
      if (!take("--rate") || !parse_number(value, o.rate_hz) || !(o.rate_hz > 0.0))
        return usage_error("--rate needs a number > 0 (Hz), got '" + value + "'");
    } else if (a == "--filter") {
      if (!take("--filter") || !parse_wrist_filter_kind(value.c_str(), o.params.kind))
        return usage_error("--filter must be madgwick or robust, got '" + value + "'");
    } else if (a == "--no-mag" && !has_eq) {
      o.params.use_mag = false;
    } else if (a == "--beta") {
      double b = 0.0;
      if (!take("--beta") || !parse_number(value, b) || b < 0.0)
        return usage_error("--beta needs a number >= 0, got '" + value + "'");
      o.params.madgwick.beta = b;
      o.beta_given = true;
    } else {
      return usage_error("unknown option '" + args[i] + "'");
    }
  }
  if (o.input.empty()) return usage_error("--input FILE is required");
  if (o.rate_hz <= 0.0) return usage_error("--rate HZ is required");
  if (o.beta_given && o.params.kind != WristFilterKind::madgwick)
    return usage_error("--beta applies to --filter madgwick only");
  return -1;
}

/// Buffered stdout writer: rows are formatted with std::to_chars into a 64 KiB buffer.
class Writer {
 public:
  ~Writer() { flush(); }
  void text(std::string_view s) {
    if (len_ + s.size() > sizeof(buf_)) flush();
    std::memcpy(buf_ + len_, s.data(), s.size());
    len_ += s.size();
  }
  void row(double t_s, Quat q) {
    if (len_ + 160 > sizeof(buf_)) flush();
    char* p = buf_ + len_;
    char* end = buf_ + sizeof(buf_);
    p = std::to_chars(p, end, t_s).ptr;
    const double v[4] = {q.w, q.x, q.y, q.z};
    for (double x : v) {
      *p++ = ',';
      p = std::to_chars(p, end, x, std::chars_format::fixed, 9).ptr;
    }
    *p++ = '\n';
    len_ = static_cast<std::size_t>(p - buf_);
  }
  void flush() {
    if (len_ > 0) std::fwrite(buf_, 1, len_, stdout);
    len_ = 0;
  }

 private:
  char buf_[1 << 16];
  std::size_t len_ = 0;
};

}  // namespace

int run_estimate(const Args& args) {
  Options o;
  if (const int rc = parse_options(args, o); rc >= 0) return rc;
  const CsvResult<ImuCsvRow> csv = read_imu_csv(o.input);
  if (!csv.ok()) {
    std::fprintf(stderr, "g2u estimate: %s\n", csv.error.c_str());
    return kExitFailure;
  }
  EstimatorCounters c;
  const std::vector<Quat> qs = estimate_series(csv.rows, o.rate_hz, o.params, &c);
  Writer out;
  out.text("t_s,qw,qx,qy,qz\n");
  for (std::size_t i = 0; i < csv.rows.size(); ++i) out.row(csv.rows[i].t_s, qs[i]);
  out.flush();
  if (c.nonfinite + c.bad_dt + c.saturated + c.mag_nonfinite + c.numeric_resets > 0) {
    std::fprintf(stderr,
                 "g2u estimate: %zu rows; skipped %llu non-finite, %llu bad time step; %llu saturated "
                 "(no acc correction); %llu non-finite mag (6-axis)\n",
                 csv.rows.size(), static_cast<unsigned long long>(c.nonfinite),
                 static_cast<unsigned long long>(c.bad_dt), static_cast<unsigned long long>(c.saturated),
                 static_cast<unsigned long long>(c.mag_nonfinite));
  }
  return std::ferror(stdout) ? kExitFailure : kExitOk;
}

}  // namespace g2u::app
