// Range checks of the post-processor's thresholds.
#include "postproc/post_options.hpp"

#include <fmt/format.h>

#include <cmath>

#include "core/input_error.hpp"

namespace sphield::postproc {

void check_options(const PostOptions& options) {
  auto fail = [](const char* name, double value, const char* range) {
    throw core::InputError(fmt::format("option --{} = {}: must be {}", name, value, range));
  };
  if (!(options.damage_threshold > 0.0 && options.damage_threshold <= 1.0)) {
    fail("damage-threshold", options.damage_threshold, "in (0, 1]");
  }
  if (!(options.link_factor > 0.0) || !std::isfinite(options.link_factor)) {
    fail("link-factor", options.link_factor, "> 0");
  }
  if (!(options.velocity_threshold_m_s >= 0.0) || !std::isfinite(options.velocity_threshold_m_s)) {
    fail("velocity-threshold", options.velocity_threshold_m_s, ">= 0 (m/s)");
  }
}

}  // namespace sphield::postproc
