#include "common/config_writer.h"

#include <fstream>

#include "common/config_reader.h"

namespace set {

void write_config_file(const std::filesystem::path& file, const nlohmann::ordered_json& j) {
  std::ofstream out(file);
  if (!out) throw ConfigError(file.string() + ": cannot write");
  out << j.dump(2) << "\n";
}

}  // namespace set
