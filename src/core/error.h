// One exception type for every user-facing failure: the message is the whole line the user
// sees ("file:line: what went wrong"), and the CLI turns it into exit code != 0.
#pragma once
#include <stdexcept>
#include <string>

namespace shadelab {

struct Error : std::runtime_error {
  using std::runtime_error::runtime_error;
};

}  // namespace shadelab
