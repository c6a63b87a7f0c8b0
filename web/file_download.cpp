// A file from disk as a download, streamed in 64 kB chunks from a handle opened when the request
// came (so a file replaced by name meanwhile still streams whole).
#include <fstream>

#include "web/server_context.h"

namespace set::web {

bool send_attachment(httplib::Response& res, const std::filesystem::path& path, const std::string& download_name,
                     const char* content_type) {
  auto file = std::make_shared<std::ifstream>(path, std::ios::binary | std::ios::ate);
  if (!*file) return false;
  const std::streamoff size = file->tellg();
  if (size < 0) return false;
  res.set_header("Content-Disposition", "attachment; filename=\"" + download_name + "\"");
  res.set_content_provider(static_cast<size_t>(size), content_type,
                           [file](size_t offset, size_t length, httplib::DataSink& sink) {
                             std::vector<char> chunk(std::min<size_t>(length, 64 * 1024));
                             file->seekg(static_cast<std::streamoff>(offset));
                             file->read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
                             std::streamsize got = file->gcount();
                             if (got <= 0) return false;
                             return sink.write(chunk.data(), static_cast<size_t>(got));
                           });
  return true;
}

}  // namespace set::web
