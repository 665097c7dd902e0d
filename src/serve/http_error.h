// An API failure with the HTTP status it answers: 400 a bad parameter (the
// message names it), 404 no such thing, 413 over a size limit, 503 busy.
#pragma once
#include <stdexcept>
#include <string>

namespace shadelab::serve {

class HttpError : public std::runtime_error {
 public:
  HttpError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

}  // namespace shadelab::serve
