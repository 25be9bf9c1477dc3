// Reading IMU and ground-truth CSV files with std::from_chars (no locale, no allocation per field).
#include "app/imu_csv.hpp"

#include <array>
#include <charconv>
#include <cstdio>
#include <limits>
#include <system_error>

namespace g2u::app {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

std::string where(std::string_view name, std::size_t line) {
  return std::string(name) + ":" + std::to_string(line) + ": ";
}

/// Splits one line into exactly N numeric fields; an empty field is NaN and flagged in `empty`.
/// Returns an error message (without location), empty on success.
template <int N>
std::string parse_fields(std::string_view line, std::array<double, N>& v, std::array<bool, N>& empty) {
  int i = 0;
  std::size_t pos = 0;
  while (true) {
    const std::size_t comma = line.find(',', pos);
    const std::string_view f =
        trim(line.substr(pos, comma == std::string_view::npos ? line.npos : comma - pos));
    if (i >= N) return "expected " + std::to_string(N) + " columns, found more";
    empty[i] = f.empty();
    if (f.empty()) {
      v[i] = std::numeric_limits<double>::quiet_NaN();
    } else {
      const char* b = f.data();
      const char* e = b + f.size();
      if (*b == '+') ++b;
      const auto r = std::from_chars(b, e, v[i]);
      if (r.ec != std::errc() || r.ptr != e)
        return "column " + std::to_string(i + 1) + ": not a number: '" + std::string(f) + "'";
    }
    ++i;
    if (comma == std::string_view::npos) break;
    pos = comma + 1;
  }
  if (i != N) return "expected " + std::to_string(N) + " columns, found " + std::to_string(i);
  return {};
}

/// Calls row(fields, empty, line_no) for every data line; checks the header first.
template <int N, typename Row, typename F>
CsvResult<Row> parse_lines(std::string_view text, std::string_view header, std::string_view name, F&& make) {
  CsvResult<Row> res;
  std::size_t line_no = 0, pos = 0;
  bool header_seen = false;
  res.rows.reserve(text.size() / 48 + 1);
  std::array<double, N> v{};
  std::array<bool, N> empty{};
  while (pos < text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    const std::string_view line = trim(text.substr(pos, nl - pos));
    pos = nl + 1;
    ++line_no;
    if (!header_seen) {
      if (line != header) {
        res.error = where(name, line_no) + "bad header '" + std::string(line.substr(0, 80)) +
                    "', expected '" + std::string(header) + "'";
        return res;
      }
      header_seen = true;
      continue;
    }
    if (line.empty()) continue;  // blank lines (e.g. at the end) are ignored
    std::string err = parse_fields<N>(line, v, empty);
    if (err.empty()) err = make(v, empty, res.rows);
    if (!err.empty()) {
      res.error = where(name, line_no) + err;
      res.rows.clear();
      return res;
    }
  }
  if (!header_seen)
    res.error = where(name, 1) + "empty file, expected the header '" + std::string(header) + "'";
  return res;
}

}  // namespace

bool read_file(const std::string& path, std::string& out) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (f == nullptr) return false;
  out.clear();
  std::array<char, 1 << 16> buf;
  std::size_t n = 0;
  while ((n = std::fread(buf.data(), 1, buf.size(), f)) > 0) out.append(buf.data(), n);
  const bool ok = std::ferror(f) == 0;
  std::fclose(f);
  return ok;
}

CsvResult<ImuCsvRow> parse_imu_csv(std::string_view text, std::string_view name) {
  return parse_lines<10, ImuCsvRow>(
      text, kImuCsvHeader, name,
      [](const std::array<double, 10>& v, const std::array<bool, 10>& e, std::vector<ImuCsvRow>& rows) {
        for (int i = 0; i < 7; ++i)
          if (e[i]) return "column " + std::to_string(i + 1) + " is empty";
        const bool no_mag = e[7] && e[8] && e[9];
        if (!no_mag && (e[7] || e[8] || e[9])) return std::string("mx,my,mz must be all given or all empty");
        ImuCsvRow r;
        r.t_s = v[0];
        r.sample.gyr_deg_s = {v[1], v[2], v[3]};
        r.sample.acc_g = {v[4], v[5], v[6]};
        r.sample.mag_uT = no_mag ? Vec3{} : Vec3{v[7], v[8], v[9]};
        r.sample.has_mag = !no_mag;
        rows.push_back(r);
        return std::string();
      });
}

CsvResult<TruthCsvRow> parse_truth_csv(std::string_view text, std::string_view name) {
  return parse_lines<6, TruthCsvRow>(
      text, kTruthCsvHeader, name,
      [](const std::array<double, 6>& v, const std::array<bool, 6>&, std::vector<TruthCsvRow>& rows) {
        rows.push_back({v[0], Quat{v[1], v[2], v[3], v[4]}, v[5] == 1.0});
        return std::string();
      });
}

CsvResult<ImuCsvRow> read_imu_csv(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) return {{}, path + ": cannot read the file"};
  return parse_imu_csv(text, path);
}

CsvResult<TruthCsvRow> read_truth_csv(const std::string& path) {
  std::string text;
  if (!read_file(path, text)) return {{}, path + ": cannot read the file"};
  return parse_truth_csv(text, path);
}

}  // namespace g2u::app
