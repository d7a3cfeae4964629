// Saved estimator state: a versioned, checksummed binary file holding the
// whole EstimatorState (options included) and the sensors' names, so that a
// run can stop and resume with the very same numbers.
//
// Layout (little-endian): the 8 bytes "BSSTATE\n", a uint32 version
// (kStateFileVersion), a uint64 payload length, the payload, and the
// FNV-1a-64 hash of the payload. The payload holds the options (window,
// max_lag, stride as int32; rate as float64; dim as int32; the backend, mapper
// and method names as strings; ego_turn and follow_changes as uint32 0 or 1;
// smoothing, neighbours, nearest_pairs and activity_window as int32),
// num_sensors, the sensor names, ring_head, samples_seen, updates, then each
// group of StateGroups() (estimator_state.hpp) in turn, each its uint64
// length and then those of its arrays the state keeps (StateArray::kept;
// before version 11 every array): the ring, the two
// averages (float64; the paper's method only) and the counts (int64), the
// part statistics (count as int64, mean and spread as float64; these two not
// for the similarity method); then the robust method's per-pair
// statistics (location, spread, mean correlation as float64, edge and weak
// counts as int64, the recent lag as float64, the age and the restarts as
// int64; none for the paper's method), its autocorrelation sums (float64, one
// row of lags per sensor) and their count (int64), and with ego_turn the
// heading of each ring slot and the heading now (float64); the similarity
// method's sums (float64) and its count (int64), its activity sums (float64)
// with the blocks' count (int64), its 64 blocks a sensor (level and step as
// float64, the count at rest as int64, the rest's sum and square and the active
// readings' deviation as float64), and its activity products (float64) with
// their count (int64); with candidate pairs their two sensors (int64 each) and
// count (int64); the parts' correlation statistics (count as int64, mean and
// spread as float64); up to kPartSignalSensors sensors, the part signals'
// shift and sum (float64), products (float64) and count (int64); last, the
// recording's last time (float64). Strings are a
// uint32 length and bytes. Doubles are stored bit for bit. Version 2 added the
// method and the robust method's statistics, version 3 follow_changes, its
// innovation test and the part statistics, version 4 an autocorrelation per
// sensor (it was their mean), version 5 smoothing, neighbours and the
// similarity method's sums, version 6 its blocks and activity sums, version 7
// nearest_pairs and the candidate pairs, version 8 activity_window (older
// files: the smoothing), version 9 the parts' correlation statistics,
// version 10 the part signals' sums, version 11 leaves out the arrays a
// method never writes (the robust, similarity and fused methods' eq. (7)
// averages; the similarity method's counts and lag statistics of body parts,
// since it searches no lags). Versions 4 to 11 are read (a version 4 file has
// the defaults of the options it lacks; a stage an older file lacks starts
// from zero; an older file's arrays the method does not keep are dropped);
// others are refused.
#ifndef BODYSCHEMA_STATE_FILE_HPP_
#define BODYSCHEMA_STATE_FILE_HPP_

#include <cstdint>
#include <string>
#include <vector>

#include "bodyschema/estimator.hpp"

namespace bodyschema {

inline constexpr uint32_t kStateFileVersion = 11;
inline constexpr uint32_t kOldestStateFileVersion = 4;

struct SavedState {
  EstimatorState state;
  std::vector<std::string> sensor_names;  // state.num_sensors of them
  // the time column's value at the last sample (its unit; 0 without one):
  // with ego_turn, the first resumed row turns rate x (its time - this)
  double last_time = 0.0;
};

// The file's bytes. Throws std::invalid_argument if the names do not match
// the state's sensor count.
std::string SerializeState(const SavedState& saved);
// The same without a SavedState (so without a copy of a large state).
std::string SerializeState(const EstimatorState& state,
                           const std::vector<std::string>& sensor_names, double last_time);
// Reads the bytes back. Throws InputError naming `name` for anything that is
// not a whole, intact state file of this version: another file, a truncated
// or corrupted one (checksum), another version, or sizes that disagree.
SavedState ParseState(const std::string& bytes, const std::string& name);

// The same through files; writing is atomic (OutputFile).
void WriteStateFile(const std::string& path, const SavedState& saved);
SavedState ReadStateFile(const std::string& path);

}  // namespace bodyschema

#endif  // BODYSCHEMA_STATE_FILE_HPP_
