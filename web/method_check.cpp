// Which methods each path takes, checked before a request's body is read: a method a route does
// not take is answered 405 with an Allow header; on a path no route serves, GET and HEAD go on to
// the static files and any other method is answered 404. A request the library could not read
// (an unknown method, a malformed request line or header) is answered 501 or 4xx. The body of a
// request answered here is never read, so the connection closes after the answer.
#include <algorithm>

#include "common/text.h"
#include "web/server_context.h"

namespace set::web {

void RouteMethods::add(const Route& route) { routes_.emplace_back(std::regex(route.path), route.method); }

std::vector<std::string> RouteMethods::allowed(const std::string& path) const {
  std::vector<std::string> methods;
  auto add = [&](const std::string& m) {
    if (std::find(methods.begin(), methods.end(), m) == methods.end()) methods.push_back(m);
  };
  for (const auto& [pattern, method] : routes_) {
    if (!std::regex_match(path, pattern)) continue;
    add(method);
    if (method == "GET") add("HEAD");  // the library answers HEAD with the GET route's headers
  }
  return methods;
}

httplib::Server::HandlerResponse check_method(const RouteMethods& routes, const httplib::Request& req,
                                              httplib::Response& res) {
  const std::vector<std::string> allowed = routes.allowed(req.path);
  const bool taken = allowed.empty() ? req.method == "GET" || req.method == "HEAD"
                                     : std::find(allowed.begin(), allowed.end(), req.method) != allowed.end();
  if (taken) return httplib::Server::HandlerResponse::Unhandled;
  if (allowed.empty()) {
    json_error(res, 404, "no such resource: " + req.method + " " + req.path);
  } else {
    res.set_header("Allow", join(allowed));
    json_error(res, 405, req.path + " takes " + join(allowed) + ", not " + req.method);
  }
  if (has_body(req)) close_after(res);
  return httplib::Server::HandlerResponse::Handled;
}

// The library sets REMOTE_ADDR once it has read the request line and headers.
bool request_was_read(const httplib::Request& req) { return req.has_header("REMOTE_ADDR"); }

void refuse_unread_request(const httplib::Request& req, httplib::Response& res) {
  static const std::vector<std::string> http_methods = {"GET",     "HEAD",    "POST",  "PUT",  "DELETE",
                                                        "CONNECT", "OPTIONS", "TRACE", "PATCH"};
  const std::string method = req.method.substr(0, 32);
  if (!method.empty() && std::find(http_methods.begin(), http_methods.end(), method) == http_methods.end())
    json_error(res, 501, "method '" + method + "' is not implemented (the routes take GET and POST)");
  else if (res.status == 414)
    json_error(res, 414, "request target too long");
  else if (res.status < 500)
    json_error(res, res.status, "malformed request line or headers");
  else
    json_error(res, res.status, "server error: the request could not be read");
  close_after(res);
}

}  // namespace set::web
