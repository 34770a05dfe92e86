#include "registration/registration_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

namespace comap::master::registration {
namespace registration_options_test {

void expect_refused(const RegistrationOptions& options, const std::string& field) {
  try {
    validate(options);
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(RegistrationOptions, DefaultsAreValid) {
  EXPECT_NO_THROW(validate(RegistrationOptions{}));
  EXPECT_NO_THROW(validate(TargetOptions{}));
}

TEST(RegistrationOptions, EachNonsenseIsRefusedByName) {
  const std::vector<std::pair<std::string, std::function<void(RegistrationOptions&)>>> cases = {
      {"source_voxel_size", [](auto& o) { o.source_voxel_size = -0.1; }},
      {"d_max_initial", [](auto& o) { o.d_max_initial = 0.0; }},
      {"d_max_final", [](auto& o) { o.d_max_final = NAN; }},
      {"d_max_final", [](auto& o) { o.d_max_final = o.d_max_initial * 2; }},
      {"resolution", [](auto& o) { o.resolution = -1; }},
      {"kernel_scale", [](auto& o) { o.kernel_scale = 0; }},
      {"kernel_scale_per_d_max", [](auto& o) { o.kernel_scale_per_d_max = -1; }},
      {"max_iterations", [](auto& o) { o.max_iterations = 0; }},
      {"translation_epsilon", [](auto& o) { o.translation_epsilon = INFINITY; }},
      {"rotation_epsilon", [](auto& o) { o.rotation_epsilon = 0; }},
      {"min_inliers", [](auto& o) { o.min_inliers = 3; }},
      {"min_residual_sigma", [](auto& o) { o.min_residual_sigma = 0; }},
      {"search_margin", [](auto& o) { o.search_margin = -0.5; }},
  };
  for (const auto& [field, spoil] : cases) {
    RegistrationOptions options;
    spoil(options);
    expect_refused(options, field);
  }
}

TEST(TargetOptions, EachNonsenseIsRefusedByName) {
  const std::vector<std::pair<std::string, std::function<void(TargetOptions&)>>> cases = {
      {"point_spacing", [](auto& o) { o.point_spacing = 0; }},
      {"normal_radius", [](auto& o) { o.normal_radius = NAN; }},
      {"min_normal_neighbours", [](auto& o) { o.min_normal_neighbours = 2; }},
      {"max_surface_variation", [](auto& o) { o.max_surface_variation = 0.5; }},
      {"search_cell_size", [](auto& o) { o.search_cell_size = -1; }},
      {"search_cell_size", [](auto& o) { o.search_cell_size = o.fine_search_cell_size / 2; }},
      {"fine_search_cell_size", [](auto& o) { o.fine_search_cell_size = o.point_spacing / 2; }},
      {"coarse_point_spacing", [](auto& o) { o.coarse_point_spacing = 0; }},
  };
  for (const auto& [field, spoil] : cases) {
    TargetOptions options;
    spoil(options);
    try {
      validate(options);
      ADD_FAILURE() << "accepted a bad " << field;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

}  // namespace registration_options_test
}  // namespace comap::master::registration
