// The behaviour registry is the one list of behaviours: scenario parsing,
// `simulate --list` and docs/scenarios.md all follow it.
#include <gtest/gtest.h>

#include <regex>
#include <set>

#include "bodyschema/format.hpp"
#include "bodyschema/sim.hpp"
#include "support/run_command.hpp"

namespace bodyschema {
namespace {

using testing::ReadFile;
using testing::TempDir;
using testing::WriteFile;

TEST(BuiltInBehaviours, NamesAndParametersAreUniqueAndDocumented) {
  std::set<std::string> names;
  for (const BehaviourInfo& b : BuiltInBehaviours()) {
    EXPECT_TRUE(names.insert(b.name).second) << b.name;
    EXPECT_FALSE(b.summary.empty()) << b.name;
    std::set<std::string> parameters;
    for (const BehaviourParameterInfo& p : b.parameters) {
      EXPECT_TRUE(parameters.insert(p.name).second) << b.name << "." << p.name;
      EXPECT_FALSE(p.meaning.empty()) << b.name << "." << p.name;
    }
  }
  EXPECT_EQ(names, (std::set<std::string>{"khepera-rotate", "khepera-turret", "khepera-random",
                                          "khepera-avoid", "khepera-follow", "quadruped-walk",
                                          "finger-strokes", "free-body-script", "sinusoid"}));
}

// docs/scenarios.md has a heading per behaviour and a row per parameter with
// the registry's default, and names no behaviour the registry lacks.
TEST(BuiltInBehaviours, DocsListEveryBehaviourAndParameterWithItsDefault) {
  const std::string docs = ReadFile(std::string(BODYSCHEMA_SOURCE_DIR) + "/docs/scenarios.md");
  ASSERT_FALSE(docs.empty());
  std::set<std::string> documented;
  const std::regex heading("\n### `([a-z-]+)`");
  for (auto it = std::sregex_iterator(docs.begin(), docs.end(), heading);
       it != std::sregex_iterator(); ++it) {
    documented.insert((*it)[1]);
  }
  std::set<std::string> registered;
  for (const BehaviourInfo& b : BuiltInBehaviours()) {
    registered.insert(b.name);
    const size_t at = docs.find("\n### `" + b.name + "`");
    ASSERT_NE(at, std::string::npos) << b.name;
    const size_t end = docs.find("\n### ", at + 1);
    const std::string section = docs.substr(at, end == std::string::npos ? end : end - at);
    for (const BehaviourParameterInfo& p : b.parameters) {
      const std::string row = "| `" + p.name + "` | " + FormatNumber(p.default_value) + " |";
      EXPECT_NE(section.find(row), std::string::npos) << b.name << ": " << row;
    }
  }
  EXPECT_EQ(documented, registered);
}

TEST(LoadScenario, AnUnknownBehaviourListsTheRegistry) {
  TempDir dir;
  WriteFile(dir / "s.json",
            "{\"models\": [\"arena.xml\", \"khepera.xml\"], \"behaviour\": {\"type\": \"fly\"}}");
  std::string list;
  for (const BehaviourInfo& b : BuiltInBehaviours()) list += (list.empty() ? "" : ", ") + b.name;
  try {
    LoadScenario(dir / "s.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()),
              dir / "s.json" + ": 'behaviour.type': 'fly' is not one of " + list);
  }
}

// A mistake found deep in a behaviour names the scenario file exactly once.
TEST(Simulation, ABehaviourErrorNamesTheFileOnce) {
  TempDir dir;
  const std::string file = dir / "s.json";
  WriteFile(file, "{\"models\": [\"arena.xml\", \"khepera.xml\"], \"behaviour\": {\"type\": "
                  "\"khepera-follow\"}}");
  const Scenario scenario = LoadScenario(file);
  try {
    Simulation simulation(scenario);
    FAIL();
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message, file + ": khepera-follow needs a body named 'leader'");
    EXPECT_EQ(message.find(file, 1), std::string::npos);
  }
}

TEST(SimulateList, ShowsEveryBehaviourWithItsDefaults) {
  TempDir dir;
  const testing::CommandResult r = testing::RunCommand(std::string(BODYSCHEMA_CLI) +
                                                       " simulate --list", dir);
  ASSERT_EQ(r.exit_code, 0);
  for (const BehaviourInfo& b : BuiltInBehaviours()) {
    EXPECT_NE(r.out.find("  " + b.name + " "), std::string::npos) << b.name;
    for (const BehaviourParameterInfo& p : b.parameters) {
      EXPECT_NE(r.out.find(p.name + "=" + FormatNumber(p.default_value)), std::string::npos)
          << b.name << "." << p.name;
    }
  }
}

}  // namespace
}  // namespace bodyschema
