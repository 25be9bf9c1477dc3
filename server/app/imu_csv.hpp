// Reading IMU and ground-truth CSV files (the `g2u estimate` input, the BROAD trials).
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "g2u/math.hpp"
#include "g2u/types.hpp"

namespace g2u::app {

/// The header line `g2u estimate` reads: s, deg/s, g, uT.
inline constexpr std::string_view kImuCsvHeader = "t_s,gx,gy,gz,ax,ay,az,mx,my,mz";
/// The header line of a truth file: IMU-to-ENU quaternion (NaN where unknown), movement 0/1.
inline constexpr std::string_view kTruthCsvHeader = "t_s,qw,qx,qy,qz,movement";

struct ImuCsvRow {
  double t_s = 0.0;  ///< time stamp as written, s
  ImuSample sample;  ///< has_mag false when the three mag fields are empty
};

struct TruthCsvRow {
  double t_s = 0.0;
  Quat q;                 ///< sensor-to-earth (ENU); NaN components where the truth is unknown
  bool movement = false;  ///< row belongs to a movement phase (scored)
};

/// Result of reading a file: rows, or an error naming the file and line ("FILE:LINE: message").
template <typename Row>
struct CsvResult {
  std::vector<Row> rows;
  std::string error;  ///< empty on success
  bool ok() const { return error.empty(); }
};

/// Parses `text` (the whole file). Numbers use std::from_chars ("nan" and "inf" are accepted and
/// later screened by the estimator); CRLF line ends and a trailing newline are fine.
CsvResult<ImuCsvRow> parse_imu_csv(std::string_view text, std::string_view name = "input");
CsvResult<ImuCsvRow> read_imu_csv(const std::string& path);
CsvResult<TruthCsvRow> parse_truth_csv(std::string_view text, std::string_view name = "truth");
CsvResult<TruthCsvRow> read_truth_csv(const std::string& path);

/// Whole file into `out`; false when it cannot be read.
bool read_file(const std::string& path, std::string& out);

}  // namespace g2u::app
