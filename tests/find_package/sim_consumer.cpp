// Simulates a few steps of a built-in scenario through the installed
// bodyschema::sim and prints the sensor count.
#include <bodyschema/sim.hpp>

#include <iostream>

int main() {
  bodyschema::Scenario scenario = bodyschema::LoadScenario("khepera-rotate");
  bodyschema::Simulation simulation(scenario);
  for (int k = 0; k < 20; ++k) simulation.Step();
  std::cout << "sensors " << simulation.sensor_names().size() << "\n";
  return simulation.sensor_names().size() == 8 ? 0 : 1;
}
