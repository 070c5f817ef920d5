#pragma once

#include <stdlib.h>

// Small worlds for the sim tests, written inline (DESIGN: sim tests use tiny inline models).

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <Eigen/Core>

#include "core/common/rng.h"
#include "core/motion/robot_model.h"
#include "sim/scenario.h"

namespace nbv::sim::testing {

// A state drawn uniformly within the robot's joint limits, one draw per dof in order.
inline Eigen::VectorXd RandomJoints(const motion::RobotModel& robot, Rng& rng) {
  Eigen::VectorXd q(robot.num_dofs());
  for (int i = 0; i < robot.num_dofs(); ++i) {
    q[i] = rng.Uniform(robot.lower_limit(i), robot.upper_limit(i));
  }
  return q;
}

inline std::string RepoPath(const std::string& relative) {
  return std::string(NBV_SOURCE_DIR) + "/" + relative;
}

// This process's own folder for scenario files (mkdtemp, made once), so that parallel test
// processes never share one.
inline const std::string& ScenarioTempDir() {
  static const std::string dir = [] {
    std::string pattern =
        (std::filesystem::temp_directory_path() / "nbvsc_scenarios_XXXXXX").string();
    return mkdtemp(pattern.data()) ? pattern : std::string("/tmp");
  }();
  return dir;
}

// Writes `yaml` to ScenarioTempDir()/<name>.yaml, a scenario file whose models_dir points at the
// repository's models, and loads it.
inline Scenario InlineScenario(const std::string& name, const std::string& yaml) {
  const std::string path = ScenarioTempDir() + "/" + name + ".yaml";
  std::ofstream(path) << "name: " << name << "\nmodels_dir: " << RepoPath("models") << "\n" << yaml;
  return LoadScenario(path);
}

// Every stage of the paper sensor profile on or off, its projector shadow included.
inline void SetPaperStages(PaperProfileConfig* paper, bool enabled) {
  paper->shadowing.enabled = enabled;
  paper->sines.enabled = enabled;
  paper->blur.enabled = enabled;
  paper->gaussian.enabled = enabled;
  paper->salt_pepper.enabled = enabled;
}

// The static arm and a floor, nothing else; all noise off. Several tests use it and CTest runs
// them in parallel processes, so each process writes its own file.
inline Scenario BareStaticScenario(const std::string& extra = "") {
  return InlineScenario("bare_static_" + std::to_string(getpid()),
                        "arm: {mount: static, mount_urdf: ur5e/static_mount.urdf}\n"
                        "noise:\n  profile: paper\n  paper:\n"
                        "    shadowing: {enabled: false}\n    sines: {enabled: false}\n"
                        "    blur: {enabled: false}\n    gaussian: {enabled: false}\n"
                        "    salt_pepper: {enabled: false}\n" +
                            extra);
}

}  // namespace nbv::sim::testing
