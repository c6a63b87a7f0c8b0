// Request bodies, read up to ServerOptions::max_body_bytes however they are sent. cpp-httplib
// 0.11.4 applies its payload limit to a Content-Length only (and then reads the whole body to skip
// it); a chunked body it reads whole into memory. Here a body over the limit is answered 413 as
// soon as that is known: from its Content-Length before a byte of it is read, or when a chunked
// body crosses the limit. The rest is never read: the connection closes after the answer.
#include <strings.h>

#include "web/server_context.h"

namespace set::web {

namespace {

bool chunked(const httplib::Request& req) {
  return strcasecmp(req.get_header_value("Transfer-Encoding").c_str(), "chunked") == 0;
}

}  // namespace

bool has_body(const httplib::Request& req) {
  return chunked(req) || req.get_header_value<uint64_t>("Content-Length") > 0;
}

void close_after(httplib::Response& res) {
  // The library closes a connection whose answer's content provider fails: this one writes the
  // whole body, then fails.
  auto body = std::make_shared<std::string>(std::move(res.body));
  res.body.clear();
  const std::string type = res.get_header_value("Content-Type");
  res.headers.erase("Content-Type");
  res.set_header("Connection", "close");
  res.set_content_provider(body->size(), type.c_str(), [body](size_t offset, size_t, httplib::DataSink& sink) {
    sink.write(body->data() + offset, body->size() - offset);
    return false;
  });
}

bool read_body(const httplib::Request& req, const httplib::ContentReader& reader, size_t max_bytes, std::string& body,
               httplib::Response& res) {
  // Without Content-Length or chunked encoding a request has no body (RFC 9112 6.3).
  bool over = req.get_header_value<uint64_t>("Content-Length") > max_bytes;
  bool read = over || !has_body(req) || reader([&](const char* data, size_t n) {
                over = body.size() + n > max_bytes;
                if (!over) body.append(data, n);
                return !over;
              });
  if (over) {
    json_error(res, 413, "request body too large (at most " + std::to_string(max_bytes) + " bytes)");
  } else if (!read) {
    json_error(res, 400, "the request body could not be read (cut off, or malformed chunks)");
  } else {
    return true;
  }
  close_after(res);
  return false;
}

}  // namespace set::web
