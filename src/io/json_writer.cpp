#include "io/json_writer.hpp"

#include "io/atomic_file.hpp"

namespace scribesph::io {

void write_json(const std::filesystem::path& path, const nlohmann::json& value, int indent) {
  std::string text = value.dump(indent, ' ', false, nlohmann::json::error_handler_t::replace);
  text += '\n';
  write_file_atomically(path, text);
}

}  // namespace scribesph::io
