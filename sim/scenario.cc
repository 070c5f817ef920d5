#include "sim/scenario.h"

#include <filesystem>
#include <fstream>
#include <set>

#include "core/common/error.h"
#include "core/config/yaml_archive.h"

namespace nbv::sim {
namespace fs = std::filesystem;

Scenario LoadScenario(const std::string& path,
                      const std::vector<std::pair<std::string, std::string>>& overrides) {
  auto reader = config::YamlReader::FromFile(path);
  for (const auto& [key, value] : overrides) reader->Override(key, value);
  Scenario scenario;
  scenario.path = path;
  scenario.config.Serialize(reader.get());
  reader->Finish();

  const ScenarioConfig& c = scenario.config;
  const fs::path models = fs::path(path).parent_path() / c.models_dir;
  auto require_file = [&](const fs::path& file, const std::string& key) {
    if (!std::ifstream(file)) {
      throw InputError(reader->Locate(key) + key + ": file not found: " + file.string());
    }
    return file.lexically_normal().string();
  };
  scenario.arm_urdf_path = require_file(models / c.arm.arm_urdf, "arm.arm_urdf");
  scenario.mount_urdf_path = require_file(models / c.arm.mount_urdf, "arm.mount_urdf");

  std::set<std::string> names;
  for (size_t i = 0; i < c.plants.size(); ++i) {
    const std::string key = "plants[" + std::to_string(i) + "]";
    if (!names.insert(c.plants[i].name).second) {
      throw InputError(reader->Locate(key + ".name") + key + ".name: duplicate plant name '" +
                       c.plants[i].name + "'");
    }
    const std::string file =
        require_file(models / "plants" / (c.plants[i].template_name + ".yaml"), key + ".template");
    scenario.plant_templates.push_back(LoadPlantTemplate(file));
  }
  return scenario;
}

}  // namespace nbv::sim
