#include "pb/core/error.hpp"

namespace pb {

void require(bool condition, const std::string& message) {
  if (!condition) throw Error(message);
}

}  // namespace pb
