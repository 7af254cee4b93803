// The UTC of a run directory's t = 0 (`sensors/utc_start.txt`, written by `iceload import nmea`):
//   unix 1440072000.123000
//   iso 2015-08-20T12:00:00.123Z
// The first line is the value; the second is for the reader of the file.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace iceload::rundir {

// ISO 8601 UTC of a Unix time, to the millisecond: "2015-08-20T12:00:00.123Z".
std::string iso8601_utc(double unix_seconds);

void write_utc_start(const std::filesystem::path& file, double unix_seconds);
// nullopt when the file does not exist; InputError naming file and line when it is malformed.
std::optional<double> read_utc_start(const std::filesystem::path& file);
// The time from one utc_start.txt's UTC to another's (`to` − `from`, s; errors as read_utc_start,
// and InputError when either file does not exist): from their decimal digits, exact but for the
// one rounding of the result, where the difference of the two doubles would keep their own
// rounding (2.4e-7 s at today's Unix times). Beyond 9 decimals: the doubles' difference.
double utc_start_offset(const std::filesystem::path& from, const std::filesystem::path& to);

}  // namespace iceload::rundir
