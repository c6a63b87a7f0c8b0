#pragma once
// A request the server refuses: the status code, the field at fault and a message for people.
// Handlers throw it; the route wrapper turns it (and the session's errors) into a JSON answer.
#include <stdexcept>
#include <string>

namespace set::web {

struct HttpError : std::runtime_error {
  HttpError(int status, std::string field, const std::string& message)
      : std::runtime_error(message), status(status), field(std::move(field)) {}
  int status;
  std::string field;  // empty when no single field is at fault
};

}  // namespace set::web
