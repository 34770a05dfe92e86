#include "registration/registration_options.h"

#include <cmath>
#include <string>

namespace comap::master::registration {
namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("registration options: ") + field + " " + what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

void validate(const TargetOptions& o) {
  require(positive(o.point_spacing), "point_spacing", "must be a finite length > 0");
  require(positive(o.normal_radius), "normal_radius", "must be a finite length > 0");
  require(o.min_normal_neighbours >= 3, "min_normal_neighbours", "must be at least 3");
  require(std::isfinite(o.max_surface_variation) && o.max_surface_variation > 0.0 &&
              o.max_surface_variation <= 1.0 / 3.0,
          "max_surface_variation", "must be in (0, 1/3]");
  require(positive(o.search_cell_size), "search_cell_size", "must be a finite length > 0");
  require(positive(o.fine_search_cell_size), "fine_search_cell_size",
          "must be a finite length > 0");
  require(o.fine_search_cell_size >= o.point_spacing, "fine_search_cell_size",
          "must not be smaller than point_spacing");
  require(o.search_cell_size >= o.fine_search_cell_size, "search_cell_size",
          "must not be smaller than fine_search_cell_size");
  require(positive(o.coarse_point_spacing) && o.coarse_point_spacing >= o.point_spacing,
          "coarse_point_spacing", "must be a finite length >= point_spacing");
}

void validate(const RegistrationOptions& o) {
  require(std::isfinite(o.source_voxel_size) && o.source_voxel_size >= 0.0, "source_voxel_size",
          "must be a finite length >= 0");
  require(positive(o.d_max_initial), "d_max_initial", "must be a finite length > 0");
  require(positive(o.d_max_final), "d_max_final", "must be a finite length > 0");
  require(o.d_max_final <= o.d_max_initial, "d_max_final", "must not exceed d_max_initial");
  require(positive(o.resolution), "resolution", "must be a finite length > 0");
  require(positive(o.kernel_scale), "kernel_scale", "must be a finite length > 0");
  require(std::isfinite(o.kernel_scale_per_d_max) && o.kernel_scale_per_d_max >= 0.0,
          "kernel_scale_per_d_max", "must be finite and >= 0");
  require(o.max_iterations >= 1, "max_iterations", "must be at least 1");
  require(positive(o.translation_epsilon), "translation_epsilon", "must be finite and > 0");
  require(positive(o.rotation_epsilon), "rotation_epsilon", "must be finite and > 0");
  require(std::isfinite(o.search_margin) && o.search_margin >= 0.0, "search_margin",
          "must be finite and >= 0");
  require(o.min_inliers >= 6, "min_inliers", "must be at least 6 (six unknowns)");
  require(positive(o.min_residual_sigma), "min_residual_sigma", "must be finite and > 0");
}

}  // namespace comap::master::registration
