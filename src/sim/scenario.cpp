// Scenario files (JSON) and where the built-in models live.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bodyschema/error.hpp"
#include "bodyschema/nearest_name.hpp"
#include "bodyschema/sim.hpp"
#include "sim/behaviour.hpp"
#include "sim/config_error.hpp"
#include "sim/json_errors.hpp"

namespace bodyschema {

namespace fs = std::filesystem;
using nlohmann::json;

std::string ModelsDirectory() {
  if (const char* env = std::getenv("BODYSCHEMA_MODELS"); env && *env) return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "bodyschema" / "models";
    if (fs::is_directory(installed / "scenarios", ec)) return installed.string();
  }
  if (fs::is_directory(fs::path(BODYSCHEMA_INSTALLED_MODELS_DIR) / "scenarios", ec)) {
    return BODYSCHEMA_INSTALLED_MODELS_DIR;
  }
  return BODYSCHEMA_SOURCE_MODELS_DIR;
}

namespace {

// Typed access to a JSON object with errors naming the key (ConfigError);
// rejects unknown keys.
class Fields {
 public:
  Fields(const json& object, std::string where) : object_(object), where_(std::move(where)) {
    if (!object_.is_object()) {
      throw sim::ConfigError((where_.empty() ? "the file" : "'" + where_ + "'") +
                             " must be a JSON object");
    }
  }
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    throw sim::ConfigError(Path(key) + ": " + message);
  }
  std::string Path(const std::string& key) const {
    return where_.empty() ? "'" + key + "'" : "'" + where_ + "." + key + "'";
  }
  bool Has(const std::string& key) const { return object_.contains(key); }
  const json& Get(const std::string& key) const { return object_.at(key); }
  double Number(const std::string& key, double fallback) const {
    if (!Has(key)) return fallback;
    const json& v = object_.at(key);
    if (!v.is_number()) Fail(key, "expected a number");
    const double value = v.get<double>();
    if (!std::isfinite(value)) Fail(key, "must be finite");
    return value;
  }
  double Positive(const std::string& key, double fallback) const {
    const double value = Number(key, fallback);
    if (!(value > 0.0)) Fail(key, "must be > 0");
    return value;
  }
  // An integer in [min, max]; values beyond are refused, never clamped or wrapped.
  int64_t Integer(const std::string& key, int64_t fallback, int64_t min, int64_t max) const {
    if (!Has(key)) return fallback;
    const json& v = object_.at(key);
    if (!v.is_number_integer()) Fail(key, "expected an integer");
    if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(max)) {
      Fail(key, "must be at most " + std::to_string(max));
    }
    const int64_t value = v.get<int64_t>();
    if (value < min) Fail(key, "must be >= " + std::to_string(min));
    if (value > max) Fail(key, "must be at most " + std::to_string(max));
    return value;
  }
  // Any integer in 0 .. 2^64 - 1.
  uint64_t Unsigned(const std::string& key, uint64_t fallback) const {
    if (!Has(key)) return fallback;
    const json& v = object_.at(key);
    if (!v.is_number_integer()) Fail(key, "expected an integer");
    if (!v.is_number_unsigned()) Fail(key, "must be >= 0");
    return v.get<uint64_t>();
  }
  std::string String(const std::string& key, const std::string& fallback) const {
    if (!Has(key)) return fallback;
    const json& v = object_.at(key);
    if (!v.is_string()) Fail(key, "expected a string");
    return v.get<std::string>();
  }
  bool Bool(const std::string& key, bool fallback) const {
    if (!Has(key)) return fallback;
    const json& v = object_.at(key);
    if (!v.is_boolean()) Fail(key, "expected true or false");
    return v.get<bool>();
  }
  std::array<double, 3> Vector3(const std::string& key, std::array<double, 3> fallback) const {
    if (!Has(key)) return fallback;
    const json& v = object_.at(key);
    if (!v.is_array() || v.size() != 3) Fail(key, "expected an array of 3 numbers");
    std::array<double, 3> out{};
    for (int k = 0; k < 3; ++k) {
      if (!v[k].is_number()) Fail(key, "expected an array of 3 numbers");
      out[k] = v[k].get<double>();
    }
    return out;
  }
  void RejectUnknown(std::initializer_list<const char*> known) const {
    for (auto it = object_.begin(); it != object_.end(); ++it) {
      if (std::none_of(known.begin(), known.end(), [&](const char* k) { return it.key() == k; })) {
        Fail(it.key(), "unknown key" + DidYouMean(it.key(), {known.begin(), known.end()}));
      }
    }
  }

 private:
  const json& object_;
  std::string where_;
};

std::string ResolveModel(const std::string& model, const fs::path& scenario_dir) {
  const fs::path candidates[] = {scenario_dir / model, fs::path(ModelsDirectory()) / model};
  for (const fs::path& p : candidates) {
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return fs::absolute(p).lexically_normal().string();
  }
  throw sim::ConfigError("model file '" + model +
                         "' not found next to the scenario or in the models folder");
}

GeneratedSkin ParseSkin(const json& value) {
  const Fields fields(value, "skin");
  fields.RejectUnknown({"rows", "cols", "pitch", "radius", "fingers", "patches"});
  if (!fields.Has("rows")) fields.Fail("rows", "missing");
  if (!fields.Has("cols")) fields.Fail("cols", "missing");
  GeneratedSkin skin;
  skin.rows = static_cast<int>(fields.Integer("rows", 0, 1, kMaxSkinTaxels));
  skin.cols = static_cast<int>(fields.Integer("cols", 0, 1, kMaxSkinTaxels));
  skin.pitch = fields.Positive("pitch", skin.pitch);
  skin.radius = fields.Number("radius", 0.0);
  skin.fingers = static_cast<int>(fields.Integer("fingers", 1, 1, kMaxSkinFingers));
  skin.patches = static_cast<int>(fields.Integer("patches", 1, 1, kMaxSkinPatches));
  if (const std::string problem = GeneratedSkinProblem(skin); !problem.empty()) {
    throw sim::ConfigError("'skin': " + problem);
  }
  return skin;
}

BehaviourConfig ParseBehaviour(const json& value) {
  const Fields fields(value, "behaviour");
  BehaviourConfig config;
  config.type = fields.String("type", "");
  const auto& registry = sim::BehaviourRegistry();
  if (std::none_of(registry.begin(), registry.end(),
                   [&](const sim::BehaviourEntry& b) { return config.type == b.info.name; })) {
    std::string list;
    std::vector<std::string> names;
    for (const auto& b : registry) {
      list += (list.empty() ? "" : ", ") + b.info.name;
      names.push_back(b.info.name);
    }
    fields.Fail("type", "'" + config.type + "' is not one of " + list +
                            DidYouMean(config.type, names));
  }
  for (auto it = value.begin(); it != value.end(); ++it) {
    const std::string& key = it.key();
    if (key == "type") continue;
    if (key == "keyframes") {
      if (!it->is_array() || it->empty()) fields.Fail(key, "expected a non-empty array");
      for (size_t k = 0; k < it->size(); ++k) {
        const Fields frame((*it)[k], "behaviour.keyframes[" + std::to_string(k) + "]");
        frame.RejectUnknown({"time", "position", "euler"});
        Keyframe keyframe;
        keyframe.time = frame.Number("time", 0.0);
        keyframe.position = frame.Vector3("position", {0, 0, 0});
        keyframe.euler = frame.Vector3("euler", {0, 0, 0});
        if (!config.keyframes.empty() && !(keyframe.time > config.keyframes.back().time)) {
          frame.Fail("time", "keyframe times must increase");
        }
        config.keyframes.push_back(keyframe);
      }
    } else if (key == "loop") {
      config.loop = fields.Bool("loop", false);
    } else if (key == "actuators") {
      if (!it->is_object()) fields.Fail(key, "expected an object of actuator names");
      for (auto a = it->begin(); a != it->end(); ++a) {
        const Fields s(*a, "behaviour.actuators." + a.key());
        s.RejectUnknown({"amplitude", "frequency", "phase", "offset"});
        config.actuators[a.key()] = Sinusoid{s.Number("amplitude", 0.0), s.Number("frequency", 0.0),
                                             s.Number("phase", 0.0), s.Number("offset", 0.0)};
      }
    } else {
      config.parameters[key] = fields.Number(key, 0.0);
    }
  }
  return config;
}

// The scenario's fields, checked; model files resolved against its folder.
Scenario ParseScenario(const json& root, const fs::path& scenario_dir) {
  const Fields fields(root, "");
  fields.RejectUnknown({"description", "models", "skin", "base_body", "light", "step",
                        "physics_substeps", "steps", "noise", "seed", "terrain", "behaviour",
                        "move_sensor", "touch"});
  Scenario scenario;
  scenario.description = fields.String("description", "");
  if (fields.Has("skin")) scenario.skin = ParseSkin(fields.Get("skin"));
  // with a generated skin the files are optional
  const char* kModels = "expected a non-empty array of MJCF file names";
  if (fields.Has("models") || scenario.skin.rows == 0) {
    if (!fields.Has("models") || !fields.Get("models").is_array()) fields.Fail("models", kModels);
    if (fields.Get("models").empty() && scenario.skin.rows == 0) fields.Fail("models", kModels);
    for (const json& model : fields.Get("models")) {
      if (!model.is_string()) fields.Fail("models", kModels);
      scenario.model_files.push_back(ResolveModel(model.get<std::string>(), scenario_dir));
    }
  }
  scenario.base_body = fields.String("base_body", "");
  scenario.light = fields.Vector3("light", scenario.light);
  scenario.step = fields.Positive("step", scenario.step);
  scenario.physics_substeps = static_cast<int>(
      fields.Integer("physics_substeps", scenario.physics_substeps, 1, kMaxPhysicsSubsteps));
  scenario.steps = fields.Integer("steps", scenario.steps, 1, kMaxScenarioSteps);
  scenario.noise = fields.Number("noise", scenario.noise);
  if (scenario.noise < 0.0) fields.Fail("noise", "must be >= 0");
  if (scenario.noise > kMaxScenarioNoise) {
    fields.Fail("noise", "must be at most " + std::to_string(static_cast<int>(kMaxScenarioNoise)));
  }
  scenario.seed = fields.Unsigned("seed", 1);
  if (fields.Has("terrain")) {
    const Fields terrain(fields.Get("terrain"), "terrain");
    terrain.RejectUnknown({"hfield", "bump_height"});
    scenario.terrain_hfield = terrain.String("hfield", "");
    scenario.terrain_bump_height = terrain.Positive("bump_height", 1.0);
  }
  if (fields.Has("touch")) {
    const Fields touch(fields.Get("touch"), "touch");
    touch.RejectUnknown({"full_scale", "binary", "threshold"});
    scenario.touch.full_scale = touch.Positive("full_scale", scenario.touch.full_scale);
    scenario.touch.binary = touch.Bool("binary", false);
    scenario.touch.threshold = touch.Positive("threshold", scenario.touch.threshold);
  }
  if (!fields.Has("behaviour")) fields.Fail("behaviour", "missing");
  scenario.behaviour = ParseBehaviour(fields.Get("behaviour"));
  if (fields.Has("move_sensor")) {
    const Fields move(fields.Get("move_sensor"), "move_sensor");
    move.RejectUnknown({"sensor", "at_step", "angle", "offset"});
    if (!move.Has("sensor")) move.Fail("sensor", "missing (the light sensor to move)");
    if (!move.Has("at_step")) move.Fail("at_step", "missing (the step after which it moves)");
    scenario.move_sensor.sensor = move.String("sensor", "");
    if (scenario.move_sensor.sensor.empty()) move.Fail("sensor", "must name a light sensor");
    scenario.move_sensor.at_step = move.Integer("at_step", 0, 1, kMaxScenarioSteps);
    scenario.move_sensor.angle = move.Number("angle", 0.0);
    scenario.move_sensor.offset = move.Vector3("offset", {0, 0, 0});
    for (double v : scenario.move_sensor.offset) {
      if (!std::isfinite(v)) move.Fail("offset", "must be finite");
    }
  }
  return scenario;
}

}  // namespace

Scenario LoadScenario(const std::string& name_or_path) {
  std::error_code ec;
  fs::path path = name_or_path;
  if (!fs::is_regular_file(path, ec)) {
    const fs::path built_in = fs::path(ModelsDirectory()) / "scenarios" / (name_or_path + ".json");
    if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(built_in, ec)) {
      path = built_in;
    } else {
      // the names alone: loading the built-ins here could fail on one of them instead
      std::vector<std::string> built_ins;
      for (fs::directory_iterator it(fs::path(ModelsDirectory()) / "scenarios", ec), end;
           !ec && it != end; it.increment(ec)) {
        if (it->path().extension() == ".json") built_ins.push_back(it->path().stem().string());
      }
      std::sort(built_ins.begin(), built_ins.end());
      throw InputError(name_or_path, 0, 0,
                       "no such scenario file or built-in scenario" +
                           DidYouMean(name_or_path, built_ins) + " (see simulate --list)");
    }
  }
  const std::string file = path.string();
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(file, 0, 0, "cannot open file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return ParseScenarioText(buffer.str(), file);
}

Scenario ParseScenarioText(const std::string& text, const std::string& file) {
  const fs::path path(file);
  // duplicate keys would silently take the last value: found while parsing
  std::vector<std::vector<std::string>> keys;
  std::string duplicate;
  const json::parser_callback_t find_duplicates = [&](int, json::parse_event_t event,
                                                      json& parsed) {
    if (event == json::parse_event_t::object_start) {
      keys.emplace_back();
    } else if (event == json::parse_event_t::object_end) {
      keys.pop_back();
    } else if (event == json::parse_event_t::key && duplicate.empty()) {
      const std::string key = parsed.get<std::string>();
      auto& seen = keys.back();
      if (std::find(seen.begin(), seen.end(), key) != seen.end()) duplicate = key;
      seen.push_back(key);
    }
    return true;
  };
  json root;
  try {
    root = json::parse(text, find_duplicates);
  } catch (const json::parse_error& e) {
    throw JsonSyntaxError(file, text, e);
  } catch (const json::exception& e) {  // e.g. a number beyond double's range
    throw InputError(file, 0, 0, std::string("invalid JSON: ") + e.what());
  }
  if (!duplicate.empty()) {
    throw InputError(file, 0, 0, "duplicate key '" + duplicate + "' (keys must be unique)");
  }

  try {
    const fs::path folder = path.has_parent_path() ? path.parent_path() : fs::path(".");
    Scenario scenario = ParseScenario(root, folder);
    scenario.file = file;
    scenario.name = path.stem().string();
    return scenario;
  } catch (const sim::ConfigError& e) {
    throw InputError(file, 0, 0, e.what());
  } catch (const json::exception& e) {
    throw InputError(file, 0, 0, e.what());
  }
}

std::vector<BuiltInScenario> BuiltInScenarios() {
  return ScenarioFiles((fs::path(ModelsDirectory()) / "scenarios").string());
}

std::vector<BuiltInScenario> ScenarioFiles(const std::string& folder) {
  std::vector<BuiltInScenario> list;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    if (entry.path().extension() != ".json") continue;
    const Scenario scenario = LoadScenario(entry.path().string());
    list.push_back({scenario.name, scenario.description});
  }
  std::sort(list.begin(), list.end(),
            [](const BuiltInScenario& a, const BuiltInScenario& b) { return a.name < b.name; });
  return list;
}

}  // namespace bodyschema
