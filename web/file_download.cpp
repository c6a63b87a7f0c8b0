// A file from disk as a download, streamed in 64 kB chunks from a handle opened when the request
// came (so a file replaced by name meanwhile still streams whole). One byte range may be asked
// for (Range: bytes=A-B, A-, -N): 206 with that part, its end cut to the file's; a range that
// starts past the end is 416. Several ranges are answered with the whole file (RFC 9110 allows it).
#include <algorithm>
#include <fstream>
#include <optional>

#include "web/server_context.h"

namespace set::web {

namespace {

struct ByteSpan {
  uint64_t from = 0, to = 0;  // inclusive
};

// The request's one range within a file of `size` bytes: the whole file when it asks for none (or
// several), nullopt when its range is not satisfiable.
std::optional<ByteSpan> requested_span(const httplib::Request& req, uint64_t size) {
  const ByteSpan whole{0, size ? size - 1 : 0};
  httplib::Ranges ranges;
  // The library checked the header's syntax before routing (a malformed one is answered 416 there).
  if (!req.has_header("Range") || !httplib::detail::parse_range_header(req.get_header_value("Range"), ranges) ||
      ranges.size() != 1)
    return whole;
  const auto [first, last] = ranges.front();
  if (first < 0 && last < 0) return whole;
  if (first < 0) {  // the last `last` bytes
    if (last == 0 || size == 0) return std::nullopt;
    return ByteSpan{size - std::min<uint64_t>(static_cast<uint64_t>(last), size), size - 1};
  }
  if (static_cast<uint64_t>(first) >= size) return std::nullopt;
  return ByteSpan{static_cast<uint64_t>(first),
                  last < 0 ? size - 1 : std::min<uint64_t>(static_cast<uint64_t>(last), size - 1)};
}

}  // namespace

void drop_library_ranges(const httplib::Request& req) {
  // The library's handlers get the request it owns as const; its ranges are only read back by it.
  const_cast<httplib::Request&>(req).ranges.clear();
}

bool send_attachment(const httplib::Request& req, httplib::Response& res, const std::filesystem::path& path,
                     const std::string& download_name, const char* content_type) {
  auto file = std::make_shared<std::ifstream>(path, std::ios::binary | std::ios::ate);
  if (!*file) return false;
  const std::streamoff end = file->tellg();
  if (end < 0) return false;
  const uint64_t size = static_cast<uint64_t>(end);
  res.set_header("Accept-Ranges", "bytes");
  const std::optional<ByteSpan> span = requested_span(req, size);
  if (!span) {
    res.set_header("Content-Range", "bytes */" + std::to_string(size));
    json_error(res, 416, "range not satisfiable: " + req.get_header_value("Range") + " of a file of " +
                             std::to_string(size) + " bytes");
    return true;
  }
  const uint64_t bytes = size ? span->to - span->from + 1 : 0;
  if (bytes < size) {
    res.status = 206;
    res.set_header("Content-Range", "bytes " + std::to_string(span->from) + "-" + std::to_string(span->to) + "/" +
                                        std::to_string(size));
  }
  res.set_header("Content-Disposition", "attachment; filename=\"" + download_name + "\"");
  const uint64_t from = span->from;
  res.set_content_provider(static_cast<size_t>(bytes), content_type,
                           [file, from](size_t offset, size_t length, httplib::DataSink& sink) {
                             std::vector<char> chunk(std::min<size_t>(length, 64 * 1024));
                             file->seekg(static_cast<std::streamoff>(from + offset));
                             file->read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
                             std::streamsize got = file->gcount();
                             if (got <= 0) return false;
                             return sink.write(chunk.data(), static_cast<size_t>(got));
                           });
  return true;
}

}  // namespace set::web
