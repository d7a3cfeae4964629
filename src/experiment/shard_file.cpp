// A shard's runs as JSON: every field of a RunResult, every double as it was.
#include "experiment/shard_file.hpp"

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "bodyschema/error.hpp"
#include "sim/json_errors.hpp"

namespace bodyschema::experiment {

namespace {

using nlohmann::json;

// The format; a file of another is refused (no reader guesses at old fields).
constexpr int kShardFormat = 1;

// JSON has no NaN or infinity: those as strings, the rest as numbers (which
// nlohmann writes with the digits that read back to the same double).
json Number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return value;
}

double NumberFrom(const json& value) {
  if (value.is_string()) {
    const std::string& text = value.get_ref<const std::string&>();
    if (text == "nan") return std::numeric_limits<double>::quiet_NaN();
    if (text == "inf") return std::numeric_limits<double>::infinity();
    if (text == "-inf") return -std::numeric_limits<double>::infinity();
  }
  if (!value.is_number()) throw std::invalid_argument("a number expected, not " + value.dump());
  return value.get<double>();
}

json MatrixJson(const Matrix& m) {
  json values = json::array();
  for (double v : m.data) values.push_back(Number(v));
  return {{"rows", m.rows}, {"cols", m.cols}, {"data", std::move(values)}};
}

Matrix MatrixFrom(const json& j) {
  Matrix m(j.at("rows").get<int>(), j.at("cols").get<int>());
  const json& values = j.at("data");
  if (m.rows < 0 || m.cols < 0 || values.size() != m.data.size()) {
    throw std::invalid_argument("a matrix of " + std::to_string(m.rows) + " x " +
                                std::to_string(m.cols) + " with " + std::to_string(values.size()) +
                                " values");
  }
  for (size_t k = 0; k < m.data.size(); ++k) m.data[k] = NumberFrom(values[k]);
  return m;
}

json ErrorsJson(const SchemaErrors& e) {
  return {{"valid", e.valid},
          {"relative", Number(e.relative)},
          {"procrustes", Number(e.procrustes)},
          {"sensors_used", e.sensors_used},
          {"frame_sensor", e.frame_sensor},
          {"frame_sensor_radius", Number(e.frame_sensor_radius)}};
}

SchemaErrors ErrorsFrom(const json& j) {
  SchemaErrors e;
  e.valid = j.at("valid").get<bool>();
  e.relative = NumberFrom(j.at("relative"));
  e.procrustes = NumberFrom(j.at("procrustes"));
  e.sensors_used = j.at("sensors_used").get<int>();
  e.frame_sensor = j.at("frame_sensor").get<int>();
  e.frame_sensor_radius = NumberFrom(j.at("frame_sensor_radius"));
  return e;
}

json RunJson(const RunResult& r) {
  json error_rows = json::array(), snapshots = json::array();
  for (const ErrorRow& row : r.error_rows) {
    error_rows.push_back({{"step", row.step}, {"errors", ErrorsJson(row.errors)}});
  }
  for (const PositionSnapshot& s : r.snapshots) {
    snapshots.push_back({{"step", s.step}, {"aligned", MatrixJson(s.aligned)}});
  }
  return {{"condition", r.condition},
          {"method", EstimatorMethodName(r.method)},
          {"run", r.run},
          {"seed", r.seed},
          {"steps", r.steps},
          {"step_seconds", Number(r.setting.step_seconds)},
          {"noise", Number(r.setting.noise)},
          {"light",
           {Number(r.setting.light[0]), Number(r.setting.light[1]), Number(r.setting.light[2])}},
          {"sensor_names", r.sensor_names},
          {"truth", MatrixJson(r.truth)},
          {"error_rows", std::move(error_rows)},
          {"snapshots", std::move(snapshots)},
          {"unmeasured_sensors", r.unmeasured_sensors},
          {"final_dissimilarity", MatrixJson(r.final_dissimilarity)},
          {"shadowed_fraction", Number(r.shadowed_fraction)},
          {"min_uprightness", Number(r.min_uprightness)},
          {"max_extent", Number(r.max_extent)},
          {"bodies", r.bodies},
          {"positions_in_body", MatrixJson(r.positions_in_body)},
          {"parts", r.parts}};
}

RunResult RunFrom(const json& j) {
  RunResult r;
  r.condition = j.at("condition").get<std::string>();
  const std::string method = j.at("method").get<std::string>();
  if (!ParseEstimatorMethod(method, &r.method)) {
    throw std::invalid_argument("unknown method '" + method + "'");
  }
  r.run = j.at("run").get<int>();
  r.seed = j.at("seed").get<uint64_t>();
  r.steps = j.at("steps").get<int64_t>();
  r.setting.step_seconds = NumberFrom(j.at("step_seconds"));
  r.setting.noise = NumberFrom(j.at("noise"));
  const json& light = j.at("light");
  if (light.size() != 3) throw std::invalid_argument("light must have 3 coordinates");
  for (int k = 0; k < 3; ++k) r.setting.light[k] = NumberFrom(light[k]);
  r.sensor_names = j.at("sensor_names").get<std::vector<std::string>>();
  r.truth = MatrixFrom(j.at("truth"));
  for (const json& row : j.at("error_rows")) {
    r.error_rows.push_back({row.at("step").get<int64_t>(), ErrorsFrom(row.at("errors"))});
  }
  for (const json& s : j.at("snapshots")) {
    r.snapshots.push_back({s.at("step").get<int64_t>(), MatrixFrom(s.at("aligned"))});
  }
  r.unmeasured_sensors = j.at("unmeasured_sensors").get<std::vector<int>>();
  r.final_dissimilarity = MatrixFrom(j.at("final_dissimilarity"));
  r.shadowed_fraction = NumberFrom(j.at("shadowed_fraction"));
  r.min_uprightness = NumberFrom(j.at("min_uprightness"));
  r.max_extent = NumberFrom(j.at("max_extent"));
  r.bodies = j.at("bodies").get<std::vector<std::string>>();
  r.positions_in_body = MatrixFrom(j.at("positions_in_body"));
  r.parts = j.at("parts").get<std::vector<int>>();
  return r;
}

json RunsJson(const std::vector<RunResult>& runs) {
  json out = json::array();
  for (const RunResult& r : runs) out.push_back(RunJson(r));
  return out;
}

std::vector<RunResult> RunsFrom(const json& j) {
  std::vector<RunResult> runs;
  for (const json& r : j) runs.push_back(RunFrom(r));
  return runs;
}

}  // namespace

std::string ShardFileText(const ShardFile& shard) {
  const json root = {{"format", kShardFormat},
                     {"version", shard.version},
                     {"plan", shard.plan},
                     {"shard", shard.index},
                     {"shards", shard.count},
                     {"command", shard.command},
                     {"wall_seconds", Number(shard.wall_seconds)},
                     {"runs", RunsJson(shard.runs)},
                     {"parts_runs", RunsJson(shard.parts_runs)}};
  return root.dump(1) + "\n";
}

ShardFile ParseShardFile(const std::string& text, const std::string& path) {
  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    throw JsonSyntaxError(path, text, e);
  } catch (const json::exception& e) {
    throw InputError(path, 0, 0, std::string("invalid JSON: ") + e.what());
  }
  try {
    if (!root.is_object() || !root.contains("format")) {
      throw std::invalid_argument("no 'format' field");
    }
    if (root.at("format") != kShardFormat) {
      throw std::invalid_argument("format " + root.at("format").dump() +
                                  ", this bodyschema reads " + std::to_string(kShardFormat));
    }
    ShardFile shard;
    shard.version = root.at("version").get<std::string>();
    shard.plan = root.at("plan").get<std::map<std::string, std::string>>();
    shard.index = root.at("shard").get<int>();
    shard.count = root.at("shards").get<int>();
    shard.command = root.at("command").get<std::string>();
    shard.wall_seconds = NumberFrom(root.at("wall_seconds"));
    shard.runs = RunsFrom(root.at("runs"));
    shard.parts_runs = RunsFrom(root.at("parts_runs"));
    if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
      throw std::invalid_argument("shard " + std::to_string(shard.index) + " of " +
                                  std::to_string(shard.count));
    }
    return shard;
  } catch (const json::exception& e) {
    throw InputError(path, 0, 0, std::string("not a shard file of bodyschema: ") + e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(path, 0, 0, std::string("not a shard file of bodyschema: ") + e.what());
  }
}

}  // namespace bodyschema::experiment
