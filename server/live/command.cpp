#include "server/live/command.hpp"

namespace psplab::live {

Reply refusal(ErrorCode code, std::string field, std::string message) {
  Reply r;
  r.ok = false;
  r.error = {code, std::move(field), std::move(message)};
  return r;
}

}  // namespace psplab::live
