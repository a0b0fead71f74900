#include "gpeio/core/types.h"

#include <cmath>
#include <stdexcept>

#include "gpeio/core/io/text.h"

namespace gpeio {

Timestamp fromSecondsChecked(double t_s, const std::string& what) {
  if (!std::isfinite(t_s) || std::abs(t_s) > kMaxAbsSeconds)
    throw std::invalid_argument(what + ": " + io::formatDouble(t_s) +
                                " s is not a finite time within +-9.2e9 s (the int64 "
                                "nanosecond range)");
  return fromSeconds(t_s);
}

}  // namespace gpeio
