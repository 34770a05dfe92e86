#include "model_fit.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "geometry/angles.h"

namespace comap::slave {

const char* to_string(RegionRejection rejection) {
  switch (rejection) {
    case RegionRejection::none:
      return "none";
    case RegionRejection::not_upright:
      return "not_upright";
    case RegionRejection::wider_than_tall:
      return "wider_than_tall";
    case RegionRejection::grazing_view:
      return "grazing_view";
    case RegionRejection::no_colour_match:
      return "no_colour_match";
    case RegionRejection::not_planar:
      return "not_planar";
    case RegionRejection::hollow:
      return "hollow";
    case RegionRejection::not_flush:
      return "not_flush";
    case RegionRejection::size:
      return "size";
    case RegionRejection::ratio:
      return "ratio";
    case RegionRejection::distance:
      return "distance";
  }
  return "unknown";
}

namespace {

using geometry::kDeg;

__attribute__((format(printf, 1, 2))) std::string format(const char* fmt, ...) {
  char buffer[200];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buffer, sizeof buffer, fmt, args);
  va_end(args);
  return buffer;
}

// A model's fit, check by check: each failure names the model and the numbers.
class Fitter {
 public:
  Fitter(const FeatureModel& m, const RegionMeasurement& s, const FeatureExtractionOptions& o)
      : m_(m), s_(s), o_(o), w_(s.width()), h_(s.height()) {}

  ModelFit run() {
    if (m_.upright && !upright()) return fit_;
    fit_.level = 3;
    if (surface()) proportions();
    return fit_;
  }

 private:
  bool fail(RegionRejection why, std::string detail) {
    fit_.failure = why;
    fit_.detail = m_.name + ": " + std::move(detail);
    return false;
  }

  // Algorithm 1's checks of an upright model: vertical, taller than wide, not grazing.
  bool upright() {
    const double tilt = std::asin(std::min(1.0, s_.sin_tilt));
    if (tilt > o_.max_tilt_deg * kDeg)
      return fail(RegionRejection::not_upright,
                  format("plane %.1f deg from vertical (max %.1f)", tilt / kDeg, o_.max_tilt_deg));
    ++fit_.level;
    if (w_ > h_)
      return fail(RegionRejection::wider_than_tall, format("%.2f m wide, %.2f m tall", w_, h_));
    ++fit_.level;
    if (s_.view_angle > o_.max_view_angle_deg * kDeg)
      return fail(
          RegionRejection::grazing_view,
          format("view angle %.1f deg (max %.1f)", s_.view_angle / kDeg, o_.max_view_angle_deg));
    return true;
  }

  // Colour, flatness, fill and, for a flush model, the surroundings.
  bool surface() {
    const RobustColour mc = m_.robust();
    dc_ = chroma_distance(s_.colour, mc);
    const double db = brightness_log_ratio(s_.colour, mc);
    fit_.score = (dc_ / m_.chroma_tolerance) * (dc_ / m_.chroma_tolerance) +
                 (db / m_.brightness_tolerance) * (db / m_.brightness_tolerance);
    if (dc_ > m_.chroma_tolerance || db > m_.brightness_tolerance)
      return fail(RegionRejection::no_colour_match,
                  format("chroma off by %.3f (max %.3f), brightness log ratio %.2f", dc_,
                         m_.chroma_tolerance, db));
    ++fit_.level;
    if (s_.rms > m_.max_plane_rms)
      return fail(RegionRejection::not_planar,
                  format("plane rms %.3f m (max %.3f)", s_.rms, m_.max_plane_rms));
    ++fit_.level;
    if (s_.fill < o_.min_fill)
      return fail(RegionRejection::hollow, format("the region covers %.0f%% of its %.2f x %.2f m "
                                                  "rectangle (min %.0f%%)",
                                                  100.0 * s_.fill, w_, h_, 100.0 * o_.min_fill));
    ++fit_.level;
    if (m_.flush && !flush()) return false;
    ++fit_.level;
    return true;
  }

  bool flush() {
    static const char* const kSide[4] = {"left", "right", "bottom", "top"};
    for (const int side : {0, 1, 3}) {
      const int total = s_.around[side], flush = s_.around_flush[side];
      if (total >= 3 && flush < o_.min_flush_share * total)
        return fail(
            RegionRejection::not_flush,
            format("%d of %d returns beyond its %s edge within %.2f m of its plane (min "
                   "%.0f%%)",
                   flush, total, kSide[side], o_.flush_tolerance, 100.0 * o_.min_flush_share));
    }
    return true;
  }

  // Size, height / width and distance.
  bool proportions() {
    const double ew = (w_ - m_.size.x()) / m_.size_tolerance.x();
    const double eh = (h_ - m_.size.y()) / m_.size_tolerance.y();
    fit_.score = ew * ew + eh * eh + (dc_ / m_.chroma_tolerance) * (dc_ / m_.chroma_tolerance);
    if (std::abs(ew) > 1.0 || std::abs(eh) > 1.0)
      return fail(RegionRejection::size,
                  format("size %.3f x %.3f m, model %.2f x %.2f m +- %.2f x %.2f", w_, h_,
                         m_.size.x(), m_.size.y(), m_.size_tolerance.x(), m_.size_tolerance.y()));
    ++fit_.level;
    const double ratio = (h_ / w_) / (m_.size.y() / m_.size.x()) - 1.0;
    if (std::abs(ratio) > m_.ratio_threshold)
      return fail(RegionRejection::ratio,
                  format("height/width %.3f is %.3f off the model's (max %.3f)", h_ / w_, ratio,
                         m_.ratio_threshold));
    ++fit_.level;
    if (s_.distance < m_.min_distance || s_.distance > m_.max_distance)
      return fail(RegionRejection::distance, format("distance %.2f m outside %.2f..%.2f m",
                                                    s_.distance, m_.min_distance, m_.max_distance));
    ++fit_.level;
    return true;
  }

  const FeatureModel& m_;
  const RegionMeasurement& s_;
  const FeatureExtractionOptions& o_;
  const double w_, h_;
  double dc_ = 0.0;  // chroma distance to the model's colour
  ModelFit fit_;
};

}  // namespace

ModelFit fit_model(const FeatureModel& model, const RegionMeasurement& region,
                   const FeatureExtractionOptions& options) {
  return Fitter(model, region, options).run();
}

ModelChoice best_model(const std::vector<FeatureModel>& models, const RegionMeasurement& region,
                       const FeatureExtractionOptions& options) {
  ModelChoice best;
  for (std::size_t mi = 0; mi < models.size(); ++mi) {
    ModelFit fit = fit_model(models[mi], region, options);
    if (best.model < 0 || fit.level > best.fit.level ||
        (fit.level == best.fit.level && fit.score < best.fit.score)) {
      best.model = static_cast<int>(mi);
      best.fit = std::move(fit);
    }
  }
  return best;
}

bool fill_matters(const std::vector<FeatureModel>& models, const RegionMeasurement& region,
                  const FeatureExtractionOptions& options) {
  const bool upright_ok =
      std::asin(std::min(1.0, region.sin_tilt)) <= options.max_tilt_deg * kDeg &&
      region.width() <= region.height();
  return upright_ok || std::any_of(models.begin(), models.end(),
                                   [](const FeatureModel& m) { return !m.upright; });
}

}  // namespace comap::slave
